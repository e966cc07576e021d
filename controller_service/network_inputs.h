// The input arrays of the two networks, composed from one joint's delay lines per eq. (2):
//   A^Φ(k) = [q(k..k-m1), q̇(k..k-m2), u(k..k-m3)],  A^Ψ(k) = [q(k..k-m4), q̇(k..k-m5), u(k..k-m6)]
// with the paper's m1..m6 = 2, 2, 0, 2, 2, 1 (section V, from its ref. [9]). Only this joint's
// signals enter: the scheme is decentralized.
//
// One extra entry ends each array: a bias input (a constant). The paper's networks have no bias,
// so the paper variant sets it to 0, which makes the entry inert; the normalized variant uses 1.
// Signals are divided by per-signal scales first (1 for the paper variant: raw SI units).
#pragma once

#include <Eigen/Core>
#include <array>

namespace armloop::controller {

struct DelayOrders {                                                     // eq. 2
  static constexpr int m1 = 2, m2 = 2, m3 = 0;                           // Φ̂: lags of q, q̇, u
  static constexpr int m4 = 2, m5 = 2, m6 = 1;                           // Ψ̂: lags of q, q̇, u
  static constexpr int kPhiInputs = (m1 + 1) + (m2 + 1) + (m3 + 1) + 1;  // + bias: 8
  static constexpr int kPsiInputs = (m4 + 1) + (m5 + 1) + (m6 + 1) + 1;  // + bias: 9
  static constexpr int kDepth = 3;  // longest history kept: lags 0..2
  // Where u(k) sits in each array (∂A_r/∂u(k) = 1 there, eqs. 10-11).
  static constexpr int kPhiU0 = (m1 + 1) + (m2 + 1);
  static constexpr int kPsiU0 = (m4 + 1) + (m5 + 1);
  static constexpr int kPsiU1 = kPsiU0 + 1;  // u(k-1)
};

using PhiInput = Eigen::Matrix<double, DelayOrders::kPhiInputs, 1>;
using PsiInput = Eigen::Matrix<double, DelayOrders::kPsiInputs, 1>;

struct SignalScales {
  double q = 1.0;     // [rad] per input unit
  double qdot = 1.0;  // [rad/s] per input unit
  double u = 1.0;     // [N·m] per input unit
  double bias = 0.0;  // value of the bias input
};

// The joint's recent q, q̇, u (lag 0 = newest). Before k = 2 the missing past of q and q̇ repeats
// the first sample (the arm is taken to have been where it started) and past torques are 0.
class JointHistory {
 public:
  // Shifts in q(k), q̇(k); u(k) is set separately once the PID has computed it.
  void push_measurement(double q, double qdot);
  void set_current_u(double u) { u_[0] = u; }
  double q(int lag) const { return q_[static_cast<std::size_t>(lag)]; }
  double qdot(int lag) const { return qdot_[static_cast<std::size_t>(lag)]; }
  double u(int lag) const { return u_[static_cast<std::size_t>(lag)]; }

  void compose(const SignalScales& s, PhiInput& a_phi, PsiInput& a_psi) const;

  // Raw access for checkpoints.
  std::array<double, DelayOrders::kDepth>& q_lags() { return q_; }
  std::array<double, DelayOrders::kDepth>& qdot_lags() { return qdot_; }
  std::array<double, DelayOrders::kDepth>& u_lags() { return u_; }
  bool started() const { return started_; }
  void mark_started() { started_ = true; }
  // Checkpoint fields (state_archive.h).
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    a(s.started_);
    a(s.q_);
    a(s.qdot_);
    a(s.u_);
  }

 private:
  bool started_ = false;
  std::array<double, DelayOrders::kDepth> q_{}, qdot_{}, u_{};
};

}  // namespace armloop::controller
