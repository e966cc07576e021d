// Rigid-body dynamics of the n-link planar point-mass arm (eq. 1 of the paper):
//
//   τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + B q̇
//
// Pure functions of (q, q̇, payload): no state, no allocation (fixed-capacity Eigen types).
//
// Method: in absolute link angles θ_a = q_1 + ... + q_a the point-mass chain has the closed form
//   M^θ_ab = μ_max(a,b) l_a l_b cos(θ_a - θ_b),   h_a = Σ_b μ_max(a,b) l_a l_b sin(θ_a - θ_b) θ̇_b²,
//   G^θ_a = g μ_a l_a cos θ_a,                    with μ_a = Σ_{j >= a} m_j (payload in m_n),
// and joint space follows from θ = T q (T lower-triangular ones): M = Tᵀ M^θ T, G = Tᵀ G^θ,
// τ^θ = T⁻ᵀ τ. For n = 2 this is the textbook two-link model (checked in the tests). Geared drives
// add their reflected rotor inertia r²J_m to M's diagonal (ArmParams::drive_inertia).
#pragma once

#include "common/joint_vector.h"
#include "plant_service/arm_params.h"

namespace armloop::plant {

class ArmDynamics {
 public:
  // Validates `params` (throws ConfigError).
  explicit ArmDynamics(const ArmParams& params);

  int joint_count() const { return n_; }
  double dt() const { return dt_; }
  const ArmParams& params() const { return params_; }

  // Joint-space mass matrix M(q) [kg·m²], symmetric positive definite.
  JointMatrix mass_matrix(const JointVector& q, double payload_kg) const;
  // Gravity torque G(q) [N·m]: the torque that holds the arm still at q.
  JointVector gravity_torque(const JointVector& q, double payload_kg) const;
  // Coriolis and centrifugal torque C(q, q̇) q̇ [N·m].
  JointVector coriolis_torque(const JointVector& q, const JointVector& qdot,
                              double payload_kg) const;
  // Forward dynamics: q̈ [rad/s²] for the applied joint torques τ [N·m] (friction included).
  JointVector acceleration(const JointVector& q, const JointVector& qdot, const JointVector& tau,
                           double payload_kg) const;
  // Inverse dynamics: τ = M q̈ + C q̇ + G + B q̇ [N·m].
  JointVector inverse_dynamics(const JointVector& q, const JointVector& qdot,
                               const JointVector& qddot, double payload_kg) const;
  // Total mechanical energy T + V [J], V = 0 at y = 0 (the base height).
  double energy(const JointVector& q, const JointVector& qdot, double payload_kg) const;

 private:
  struct Absolute;  // θ, θ̇, their sines and cosines, μ: shared by every quantity above
  Absolute absolute(const JointVector& q, const JointVector& qdot, double payload_kg) const;
  JointMatrix absolute_mass_matrix(const Absolute& a) const;
  JointMatrix joint_mass_matrix(const JointMatrix& absolute_mass) const;
  JointVector absolute_gravity(const Absolute& a) const;
  JointVector absolute_coriolis(const Absolute& a) const;

  ArmParams params_;
  int n_;
  double dt_;
  JointVector lengths_;
  JointVector masses_;
  JointVector friction_;
  JointVector drive_;        // r²J_m per joint [kg·m²]
  bool has_drives_ = false;  // any > 0: solve in joint space
};

}  // namespace armloop::plant
