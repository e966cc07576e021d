// Parameters of the simulated arm: an n-link planar serial arm with point masses at the distal end
// of each link, moving in a vertical plane. The defaults are the paper's two-link arm (section V).
//
// Conventions (docs/architecture.md, "Plant conventions"):
//   - q_1 is measured from the horizontal x axis, counter-clockwise positive; q_i (i > 1) is the
//     angle of link i relative to link i-1. Gravity acts along -y, in the arm's plane.
//   - The payload is an extra point mass at the distal end of link `payload_link` (default the
//     last: the paper's "point mass of the second link" goes from m2 = 8 kg to m2 + payload =
//     16 kg).
#pragma once

#include <vector>

namespace armloop::plant {

struct ArmParams {
  std::vector<double> link_lengths{0.5, 0.5};  // l_i [m]; l1 = l2 = 0.5 m, section V
  std::vector<double> link_masses{10.0, 8.0};  // m_i [kg] at the distal ends; m1 = 10, m2 = 8, §V
  std::vector<double> viscous_friction{};      // b_i [N·m·s/rad] per joint; empty = none (§II)
  // r_i² J_m,i [kg·m²] per joint: the motor's rotor seen through its gear of ratio r_i, spinning
  // with the joint's own angle (Spong's model; its gyroscopic coupling neglected). Added to M's
  // diagonal. Empty = none: direct drive, the paper's arm.
  std::vector<double> drive_inertia{};
  double gravity = 9.81;  // g [m/s²], along -y in the plane of motion
  double dt = 0.002;      // integration step [s]; RK4 at 0.002 s, section V
  int payload_link = 0;   // 1..n: the link carrying the payload; 0 = last

  int joint_count() const { return static_cast<int>(link_lengths.size()); }
  // 0-based index of the link carrying the payload.
  int payload_index() const { return payload_link == 0 ? joint_count() - 1 : payload_link - 1; }

  // Throws ConfigError naming the first bad value: 1..kMaxJoints links, lengths and masses finite
  // and > 0, as many masses (and frictions and drive inertias, when given) as links, frictions
  // and drive inertias finite and >= 0,
  // gravity finite and >= 0, dt finite and > 0, payload_link within 0..n.
  void validate() const;
};

// Nominal inertias of the paper's arm, what its gains and brakes are designed on when a scenario
// gives none: J = (10, 2) kg·m². J2 = m2 l2²; J1 = 10 is M11 = (m1+m2) l1² + m2 l2² + 2 m2 l1 l2
// cos q2 at cos q2 ≈ 0.9 (M11 spans 2.5..10.5).
inline constexpr double kPaperNominalInertia[2] = {10.0, 2.0};

}  // namespace armloop::plant
