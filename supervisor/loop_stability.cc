#include "supervisor/loop_stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/errors.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::supervisor {
namespace {

using Eigen::MatrixXd;

// A = ∂f/∂(q, q̇) and B = ∂f/∂τ of the forward dynamics at (q, q̇, τ), by central differences
// with steps scaled to each variable.
void linearize(const plant::ArmDynamics& arm, const JointVector& q, const JointVector& qdot,
               const JointVector& tau, double payload, MatrixXd& a, MatrixXd& b) {
  const int n = arm.joint_count();
  a = MatrixXd::Zero(2 * n, 2 * n);
  b = MatrixXd::Zero(2 * n, n);
  a.block(0, n, n, n).setIdentity();
  const auto diff = [&](const JointVector& qa, const JointVector& va, const JointVector& ta,
                        const JointVector& qb, const JointVector& vb, const JointVector& tb,
                        double h) -> JointVector {
    return (arm.acceleration(qa, va, ta, payload) - arm.acceleration(qb, vb, tb, payload)) /
           (2.0 * h);
  };
  for (int i = 0; i < n; ++i) {
    const double hq = 1e-6;
    JointVector qp = q, qm = q;
    qp[i] += hq;
    qm[i] -= hq;
    a.block(n, i, n, 1) = diff(qp, qdot, tau, qm, qdot, tau, hq);
    const double hv = 1e-6 * std::max(1.0, std::abs(qdot[i]));
    JointVector vp = qdot, vm = qdot;
    vp[i] += hv;
    vm[i] -= hv;
    a.block(n, n + i, n, 1) = diff(q, vp, tau, q, vm, tau, hv);
    const double ht = 1e-6 * std::max(1.0, std::abs(tau[i]));
    JointVector tp = tau, tm = tau;
    tp[i] += ht;
    tm[i] -= ht;
    b.block(n, i, n, 1) = diff(q, qdot, tp, q, qdot, tm, ht);
  }
}

}  // namespace

LoopStability::LoopStability(const plant::ArmParams& arm, const contract::Reference& reference,
                             double duration_s, std::vector<double> payloads_kg,
                             double sample_period_s)
    : n_(arm.joint_count()), dt_(arm.dt) {
  const plant::ArmDynamics dynamics(arm);
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw ConfigError("loop stability: the sample period must be finite and > 0");
  }
  if (payloads_kg.empty()) throw ConfigError("loop stability: no payload to check");
  if (reference.joint_count() != n_) {
    throw ConfigError("loop stability: the reference has " +
                      std::to_string(reference.joint_count()) + " joints, the arm " +
                      std::to_string(n_));
  }
  std::sort(payloads_kg.begin(), payloads_kg.end());
  payloads_kg.erase(std::unique(payloads_kg.begin(), payloads_kg.end()), payloads_kg.end());

  const double inf = std::numeric_limits<double>::infinity();
  inertia_.assign(static_cast<std::size_t>(n_), {inf, -inf, inf, -inf, inf});
  const int samples = std::max(1, static_cast<int>(std::ceil(duration_s / sample_period_s)));
  JointVector q;
  MatrixXd a, b;
  MatrixXd augmented = MatrixXd::Zero(3 * n_, 3 * n_);
  for (int s = 0; s <= samples; ++s) {
    const double t = std::min(duration_s, s * sample_period_s);
    reference.position(t, q);
    for (const double payload : payloads_kg) {
      const JointMatrix m = dynamics.mass_matrix(q, payload);
      const JointMatrix m_inv = m.inverse();
      for (int j = 0; j < n_; ++j) {
        JointInertiaRange& r = inertia_[static_cast<std::size_t>(j)];
        r.diagonal_min = std::min(r.diagonal_min, m(j, j));
        r.diagonal_max = std::max(r.diagonal_max, m(j, j));
        r.effective_min = std::min(r.effective_min, 1.0 / m_inv(j, j));
        r.effective_max = std::max(r.effective_max, 1.0 / m_inv(j, j));
        const double h = 1e-6;
        JointVector qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const double stiffness =
            (dynamics.gravity_torque(qp, payload)[j] - dynamics.gravity_torque(qm, payload)[j]) /
            (2.0 * h);
        r.gravity_stiffness_min = std::min(r.gravity_stiffness_min, stiffness);
      }
      // Linearized at rest at the reference's pose, held by the gravity torque (see the header).
      const JointVector rest = JointVector::Zero(n_);
      const JointVector tau = dynamics.gravity_torque(q, payload);
      linearize(dynamics, q, rest, tau, payload, a, b);
      // exp([[A, B], [0, 0]] dt) = [[Φ, Γ], [0, I]]: the exact step with the torque held.
      augmented.topLeftCorner(2 * n_, 2 * n_) = a * dt_;
      augmented.topRightCorner(2 * n_, n_) = b * dt_;
      const MatrixXd e = augmented.exp();
      points_.push_back(
          {t, payload, e.topLeftCorner(2 * n_, 2 * n_), e.topRightCorner(2 * n_, n_)});
    }
  }
}

LoopStabilityResult LoopStability::check(const std::vector<controller::PidGains>& gains) const {
  if (static_cast<int>(gains.size()) != n_) {
    throw ConfigError("loop stability: " + std::to_string(gains.size()) + " joints' gains for " +
                      std::to_string(n_) + " joints");
  }
  const int n = n_;
  // u = D1 ε(k) + D2 Σ_{l<k} ε(l) - D3 ε(k-1), from eq. 3 with the sum including ε(k).
  Eigen::VectorXd d1(n), d2(n), d3(n);
  for (int j = 0; j < n; ++j) {
    const controller::PidGains& k = gains[static_cast<std::size_t>(j)];
    d1[j] = k[0] + k[1] + k[2];
    d2[j] = k[1];
    d3[j] = k[2];
  }
  LoopStabilityResult worst;
  worst.spectral_radius = -1.0;
  MatrixXd cl = MatrixXd::Zero(4 * n, 4 * n);
  MatrixXd reduced;
  std::vector<int> kept;
  for (int i = 0; i < 4 * n; ++i) {
    if (i < 2 * n || i >= 3 * n || d2[i - 2 * n] != 0.0) kept.push_back(i);
  }
  Eigen::EigenSolver<MatrixXd> solver;
  for (const Point& p : points_) {
    // Rows of (δq, δq̇)(k+1) = Φ (δq, δq̇) + Γ u; then Σ(k) = Σ(k-1) + ε(k); ε_prev = ε(k).
    cl.setZero();
    cl.topLeftCorner(2 * n, 2 * n) = p.phi;
    cl.block(0, 0, 2 * n, n) += p.gamma * d1.asDiagonal();
    cl.block(0, 2 * n, 2 * n, n) = p.gamma * d2.asDiagonal();
    cl.block(0, 3 * n, 2 * n, n) = -p.gamma * d3.asDiagonal();
    cl.block(2 * n, 0, n, n).setIdentity();
    cl.block(2 * n, 2 * n, n, n).setIdentity();
    cl.block(3 * n, 0, n, n).setIdentity();
    // A joint without integral gain leaves its sum out of the loop: that state's eigenvalue 1 is
    // no mode of the arm's, so the state is dropped.
    if (kept.size() < static_cast<std::size_t>(4 * n)) {
      reduced = cl(kept, kept);
      solver.compute(reduced, true);
    } else {
      solver.compute(cl, true);
    }
    if (solver.info() != Eigen::Success) {
      throw ConfigError("loop stability: no eigenvalues at t = " + std::to_string(p.t_s) + " s");
    }
    int at = 0;
    const double rho = solver.eigenvalues().cwiseAbs().maxCoeff(&at);
    if (rho > worst.spectral_radius) {
      worst.spectral_radius = rho;
      worst.t_s = p.t_s;
      worst.payload_kg = p.payload_kg;
      const Eigen::VectorXcd v = solver.eigenvectors().col(at);
      v.head(n).cwiseAbs().maxCoeff(&worst.leading_joint);
    }
  }
  return worst;
}

}  // namespace armloop::supervisor
