// The decentralized PID loops' discrete-time stability, checked when a scenario is loaded
// (issue 19; docs/method.md, "Gains and the arm's effective inertia").
//
// Every joint runs the discrete PID of eq. (3) on its own error, u_j(k) = K1 ε_j(k) + K2 Σε_j +
// K3 Δε_j, at the plant's step dt, the torque held over the step (lockstep: u(k) from q(k)). At
// rest at the reference's pose q_d(t), held by the gravity torque, with payload p, the arm is
// linearized,
//   δẋ = A δx + B δu,   x = (q, q̇),   A = ∂f/∂x, B = ∂f/∂τ = M⁻¹,   f: forward dynamics,
// (central differences of plant::ArmDynamics::acceleration: gravity's stiffness and friction; the
// motion's Coriolis and ∂M/∂q·q̈_d terms are left out, docs/method.md), discretized exactly with
// the torque held (zero-order hold), and closed with every joint's PID: a 4n-state linear map
// z(k+1) = Φ_cl z(k), z = (δq(k), δq̇(k), Σ_{l<k} ε(l), ε(k-1)). The loops are called stable when
// its spectral radius is below 1 at every sampled time and payload. Frozen time: a heuristic,
// neither necessary nor sufficient for the moving arm, and on the cautious side where measured (a
// refused point can run without diverging, docs/method.md).
//
// Pure: no I/O, no DDS; deterministic.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller_service/pid_gains.h"
#include "plant_service/arm_params.h"
#include "run_contract/reference.h"

namespace armloop::supervisor {

// What one joint sees along the reference over the payloads: its diagonal inertia M_jj and its
// effective inertia 1/(M⁻¹)_jj (the inertia it feels while the other joints move freely).
struct JointInertiaRange {
  double diagonal_min = 0.0, diagonal_max = 0.0;    // M_jj [kg·m²]
  double effective_min = 0.0, effective_max = 0.0;  // 1/(M⁻¹)_jj [kg·m²]
  // ∂G_j/∂q_j [N·m/rad], gravity's stiffness on the joint: negative where gravity pushes the
  // joint away from the pose (a link pointing up), which the proportional gain must overcome.
  double gravity_stiffness_min = 0.0;
};

// The worst point of a check.
struct LoopStabilityResult {
  double spectral_radius = 0.0;  // the largest over the sampled times and payloads
  double t_s = 0.0;              // where it is reached
  double payload_kg = 0.0;
  int leading_joint = 0;  // 0-based: the joint with the largest share of that mode's q part
  bool stable() const { return spectral_radius < 1.0; }
};

class LoopStability {
 public:
  // Samples the reference every `sample_period_s` over [0, duration_s] (both ends), at each of
  // `payloads_kg`. Throws ConfigError for a bad arm, a non-positive period or no payload.
  LoopStability(const plant::ArmParams& arm, const contract::Reference& reference,
                double duration_s, std::vector<double> payloads_kg, double sample_period_s);

  int joint_count() const { return n_; }
  double dt() const { return dt_; }
  // One per joint.
  const std::vector<JointInertiaRange>& inertia() const { return inertia_; }
  // The worst spectral radius with joint j's gains gains[j] (one per joint).
  LoopStabilityResult check(const std::vector<controller::PidGains>& gains) const;

 private:
  struct Point {
    double t_s, payload_kg;
    Eigen::MatrixXd phi;    // 2n × 2n: the arm's step with the torque held
    Eigen::MatrixXd gamma;  // 2n × n: the held torque's effect over the step
  };
  int n_;
  double dt_;
  std::vector<Point> points_;
  std::vector<JointInertiaRange> inertia_;
};

}  // namespace armloop::supervisor
