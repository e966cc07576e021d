#include "controller_service/network_inputs.h"

namespace armloop::controller {

void JointHistory::push_measurement(double q, double qdot) {
  if (!started_) {
    q_.fill(q);
    qdot_.fill(qdot);
    u_.fill(0.0);
    started_ = true;
    return;
  }
  for (int lag = DelayOrders::kDepth - 1; lag > 0; --lag) {
    const auto i = static_cast<std::size_t>(lag);
    q_[i] = q_[i - 1];
    qdot_[i] = qdot_[i - 1];
    u_[i] = u_[i - 1];
  }
  q_[0] = q;
  qdot_[0] = qdot;
  u_[0] = u_[1];  // until set_current_u()
}

void JointHistory::compose(const SignalScales& s, PhiInput& a_phi, PsiInput& a_psi) const {
  using D = DelayOrders;
  int r = 0;
  for (int lag = 0; lag <= D::m1; ++lag) a_phi[r++] = q(lag) / s.q;
  for (int lag = 0; lag <= D::m2; ++lag) a_phi[r++] = qdot(lag) / s.qdot;
  for (int lag = 0; lag <= D::m3; ++lag) a_phi[r++] = u(lag) / s.u;
  a_phi[r] = s.bias;
  r = 0;
  for (int lag = 0; lag <= D::m4; ++lag) a_psi[r++] = q(lag) / s.q;
  for (int lag = 0; lag <= D::m5; ++lag) a_psi[r++] = qdot(lag) / s.qdot;
  for (int lag = 0; lag <= D::m6; ++lag) a_psi[r++] = u(lag) / s.u;
  a_psi[r] = s.bias;
}

}  // namespace armloop::controller
