#include "plant_service/arm_dynamics.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace armloop::plant {
namespace {

// θ = T q with T lower-triangular ones: θ_a = Σ_{k<=a} q_k.
JointVector cumulative_sum(const JointVector& q) {
  JointVector theta(q.size());
  double acc = 0.0;
  for (Eigen::Index a = 0; a < q.size(); ++a) theta[a] = (acc += q[a]);
  return theta;
}

// Tᵀ x: (Tᵀ x)_a = Σ_{b>=a} x_b.
JointVector transpose_t_times(const JointVector& x) {
  JointVector y(x.size());
  double acc = 0.0;
  for (Eigen::Index a = x.size() - 1; a >= 0; --a) y[a] = (acc += x[a]);
  return y;
}

// T⁻ᵀ τ: τ^θ_a = τ_a - τ_{a+1}.
JointVector inverse_transpose_t_times(const JointVector& tau) {
  JointVector y(tau.size());
  const Eigen::Index n = tau.size();
  for (Eigen::Index a = 0; a < n; ++a) y[a] = tau[a] - (a + 1 < n ? tau[a + 1] : 0.0);
  return y;
}

// T⁻¹ θ̈: q̈_a = θ̈_a - θ̈_{a-1}.
JointVector inverse_t_times(const JointVector& theta_ddot) {
  JointVector y(theta_ddot.size());
  for (Eigen::Index a = 0; a < theta_ddot.size(); ++a) {
    y[a] = theta_ddot[a] - (a > 0 ? theta_ddot[a - 1] : 0.0);
  }
  return y;
}

}  // namespace

struct ArmDynamics::Absolute {
  JointVector cos_theta, sin_theta, theta_dot, mu;
};

ArmDynamics::ArmDynamics(const ArmParams& params) : params_(params) {
  params_.validate();
  n_ = params_.joint_count();
  dt_ = params_.dt;
  lengths_ = Eigen::Map<const Eigen::VectorXd>(params_.link_lengths.data(), n_);
  masses_ = Eigen::Map<const Eigen::VectorXd>(params_.link_masses.data(), n_);
  friction_ =
      params_.viscous_friction.empty()
          ? JointVector(JointVector::Zero(n_))
          : JointVector(Eigen::Map<const Eigen::VectorXd>(params_.viscous_friction.data(), n_));
  drive_ = params_.drive_inertia.empty()
               ? JointVector(JointVector::Zero(n_))
               : JointVector(Eigen::Map<const Eigen::VectorXd>(params_.drive_inertia.data(), n_));
  has_drives_ = (drive_.array() > 0.0).any();
}

ArmDynamics::Absolute ArmDynamics::absolute(const JointVector& q, const JointVector& qdot,
                                            double payload_kg) const {
  Absolute a;
  const JointVector theta = cumulative_sum(q);
  a.cos_theta = theta.array().cos();
  a.sin_theta = theta.array().sin();
  a.theta_dot = cumulative_sum(qdot);
  a.mu.resize(n_);
  // μ_j = Σ_{k >= j} m_k, the payload counted on its link (and so on every link before it).
  const int payload_at = params_.payload_index();
  double acc = 0.0;
  for (int j = n_ - 1; j >= 0; --j) {
    a.mu[j] = (acc += j == payload_at ? masses_[j] + payload_kg : masses_[j]);
  }
  return a;
}

JointMatrix ArmDynamics::absolute_mass_matrix(const Absolute& a) const {
  JointMatrix m(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = i; j < n_; ++j) {
      // cos(θ_i - θ_j) = cos θ_i cos θ_j + sin θ_i sin θ_j
      const double c = a.cos_theta[i] * a.cos_theta[j] + a.sin_theta[i] * a.sin_theta[j];
      m(i, j) = m(j, i) = a.mu[j] * lengths_[i] * lengths_[j] * c;
    }
  }
  return m;
}

JointVector ArmDynamics::absolute_gravity(const Absolute& a) const {
  return params_.gravity * (a.mu.array() * lengths_.array() * a.cos_theta.array()).matrix();
}

JointVector ArmDynamics::absolute_coriolis(const Absolute& a) const {
  JointVector h = JointVector::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (i == j) continue;
      // sin(θ_i - θ_j) = sin θ_i cos θ_j - cos θ_i sin θ_j
      const double s = a.sin_theta[i] * a.cos_theta[j] - a.cos_theta[i] * a.sin_theta[j];
      h[i] +=
          a.mu[std::max(i, j)] * lengths_[i] * lengths_[j] * s * a.theta_dot[j] * a.theta_dot[j];
    }
  }
  return h;
}

JointMatrix ArmDynamics::joint_mass_matrix(const JointMatrix& m_abs) const {
  // M = Tᵀ M^θ T (row and column suffix sums) + the drives' r²J_m on the diagonal.
  JointMatrix m(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = i; j < n_; ++j) m(i, j) = m(j, i) = m_abs.bottomRightCorner(n_ - i, n_ - j).sum();
  }
  m.diagonal() += drive_;
  return m;
}

JointMatrix ArmDynamics::mass_matrix(const JointVector& q, double payload_kg) const {
  return joint_mass_matrix(absolute_mass_matrix(absolute(q, JointVector::Zero(n_), payload_kg)));
}

JointVector ArmDynamics::gravity_torque(const JointVector& q, double payload_kg) const {
  return transpose_t_times(absolute_gravity(absolute(q, JointVector::Zero(n_), payload_kg)));
}

JointVector ArmDynamics::coriolis_torque(const JointVector& q, const JointVector& qdot,
                                         double payload_kg) const {
  return transpose_t_times(absolute_coriolis(absolute(q, qdot, payload_kg)));
}

JointVector ArmDynamics::acceleration(const JointVector& q, const JointVector& qdot,
                                      const JointVector& tau, double payload_kg) const {
  const Absolute a = absolute(q, qdot, payload_kg);
  const JointVector tau_joint = tau - friction_.cwiseProduct(qdot);
  if (has_drives_) {
    // The drives live in joint space: (Tᵀ M^θ T + D) q̈ = τ − B q̇ − Tᵀ (h + G).
    const JointVector rhs =
        tau_joint - transpose_t_times(absolute_coriolis(a) + absolute_gravity(a));
    const Eigen::LLT<JointMatrix> llt(joint_mass_matrix(absolute_mass_matrix(a)));
    return llt.solve(rhs);
  }
  // Direct drive: solved in absolute angles, M^θ θ̈ = T⁻ᵀ (τ − B q̇) − h − G.
  const JointVector rhs =
      inverse_transpose_t_times(tau_joint) - absolute_coriolis(a) - absolute_gravity(a);
  const Eigen::LLT<JointMatrix> llt(absolute_mass_matrix(a));
  return inverse_t_times(llt.solve(rhs));
}

JointVector ArmDynamics::inverse_dynamics(const JointVector& q, const JointVector& qdot,
                                          const JointVector& qddot, double payload_kg) const {
  const Absolute a = absolute(q, qdot, payload_kg);
  const JointVector tau_abs =
      absolute_mass_matrix(a) * cumulative_sum(qddot) + absolute_coriolis(a) + absolute_gravity(a);
  return transpose_t_times(tau_abs) + friction_.cwiseProduct(qdot) + drive_.cwiseProduct(qddot);
}

double ArmDynamics::energy(const JointVector& q, const JointVector& qdot, double payload_kg) const {
  const Absolute a = absolute(q, qdot, payload_kg);
  const double kinetic = 0.5 * a.theta_dot.dot(absolute_mass_matrix(a) * a.theta_dot) +
                         0.5 * qdot.dot(drive_.cwiseProduct(qdot));
  const double potential =
      params_.gravity * (a.mu.array() * lengths_.array() * a.sin_theta.array()).sum();
  return kinetic + potential;
}

}  // namespace armloop::plant
