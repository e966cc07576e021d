#include "controller_service/network_inputs.h"

#include <gtest/gtest.h>

namespace armloop::controller {
namespace {

using D = DelayOrders;

// Pushes k = 0, 1, 2 with q(k) = k + 1, q̇(k) = 10 (k + 1), u(k) = 100 (k + 1).
JointHistory three_steps() {
  JointHistory h;
  for (int k = 0; k < 3; ++k) {
    const double n = k + 1.0;
    h.push_measurement(n, 10.0 * n);
    h.set_current_u(100.0 * n);
  }
  return h;
}

TEST(DelayOrdersTest, MatchThePaperAndIndexTheTorqueEntries) {
  // m1..m6 = 2, 2, 0, 2, 2, 1 (section V); one bias entry ends each array.
  EXPECT_EQ(D::m1, 2);
  EXPECT_EQ(D::m2, 2);
  EXPECT_EQ(D::m3, 0);
  EXPECT_EQ(D::m4, 2);
  EXPECT_EQ(D::m5, 2);
  EXPECT_EQ(D::m6, 1);
  EXPECT_EQ(D::kPhiInputs, 3 + 3 + 1 + 1);
  EXPECT_EQ(D::kPsiInputs, 3 + 3 + 2 + 1);
  // u(k) follows the three q and three q̇ entries in both arrays; u(k-1) follows it in A^Ψ.
  EXPECT_EQ(D::kPhiU0, 6);
  EXPECT_EQ(D::kPsiU0, 6);
  EXPECT_EQ(D::kPsiU1, 7);
}

TEST(JointHistoryTest, ComposesBothArraysPerEquationTwo) {
  const JointHistory h = three_steps();
  const SignalScales unit;  // scales 1, bias 0 (the paper's raw inputs)
  PhiInput a_phi;
  PsiInput a_psi;
  h.compose(unit, a_phi, a_psi);
  // A^Φ = [q(2), q(1), q(0), q̇(2), q̇(1), q̇(0), u(2), bias].
  PhiInput phi_expected;
  phi_expected << 3, 2, 1, 30, 20, 10, 300, 0;
  EXPECT_EQ(a_phi, phi_expected);
  // A^Ψ = [q(2), q(1), q(0), q̇(2), q̇(1), q̇(0), u(2), u(1), bias].
  PsiInput psi_expected;
  psi_expected << 3, 2, 1, 30, 20, 10, 300, 200, 0;
  EXPECT_EQ(a_psi, psi_expected);
}

TEST(JointHistoryTest, DividesByTheScalesAndAppendsTheBias) {
  const JointHistory h = three_steps();
  const SignalScales s{/*q=*/2.0, /*qdot=*/5.0, /*u=*/50.0, /*bias=*/1.0};
  PhiInput a_phi;
  PsiInput a_psi;
  h.compose(s, a_phi, a_psi);
  // q / 2, q̇ / 5, u / 50 (all exact in binary), then the bias value 1.
  PhiInput phi_expected;
  phi_expected << 1.5, 1.0, 0.5, 6, 4, 2, 6, 1;
  EXPECT_EQ(a_phi, phi_expected);
  PsiInput psi_expected;
  psi_expected << 1.5, 1.0, 0.5, 6, 4, 2, 6, 4, 1;
  EXPECT_EQ(a_psi, psi_expected);
  EXPECT_EQ(a_phi[D::kPhiU0], h.u(0) / s.u);
  EXPECT_EQ(a_psi[D::kPsiU0], h.u(0) / s.u);
  EXPECT_EQ(a_psi[D::kPsiU1], h.u(1) / s.u);
}

TEST(JointHistoryTest, MissingLagsRepeatTheFirstSampleBeforeKTwo) {
  JointHistory h;
  EXPECT_FALSE(h.started());
  h.push_measurement(1.0, 10.0);
  h.set_current_u(100.0);
  EXPECT_TRUE(h.started());
  // k = 0: q and q̇ lags all repeat the first sample. No torque precedes k = 0, so u(-1) = 0
  // (the delay line of u starts at 0, not at u(0)).
  for (int lag = 0; lag < D::kDepth; ++lag) {
    EXPECT_EQ(h.q(lag), 1.0) << "lag " << lag;
    EXPECT_EQ(h.qdot(lag), 10.0) << "lag " << lag;
  }
  EXPECT_EQ(h.u(0), 100.0);
  EXPECT_EQ(h.u(1), 0.0);

  PhiInput a_phi;
  PsiInput a_psi;
  h.compose(SignalScales{}, a_phi, a_psi);
  PhiInput phi0;
  phi0 << 1, 1, 1, 10, 10, 10, 100, 0;
  EXPECT_EQ(a_phi, phi0);
  PsiInput psi0;
  psi0 << 1, 1, 1, 10, 10, 10, 100, 0, 0;
  EXPECT_EQ(a_psi, psi0);

  // k = 1: lag 2 still holds the first sample.
  h.push_measurement(2.0, 20.0);
  h.set_current_u(200.0);
  h.compose(SignalScales{}, a_phi, a_psi);
  PhiInput phi1;
  phi1 << 2, 1, 1, 20, 10, 10, 200, 0;
  EXPECT_EQ(a_phi, phi1);
  PsiInput psi1;
  psi1 << 2, 1, 1, 20, 10, 10, 200, 100, 0;
  EXPECT_EQ(a_psi, psi1);
}

TEST(JointHistoryTest, CurrentTorqueHoldsThePreviousOneUntilSet) {
  JointHistory h = three_steps();
  h.push_measurement(4.0, 40.0);
  // Until set_current_u(), u(k) repeats u(k-1) = 300.
  EXPECT_EQ(h.u(0), 300.0);
  EXPECT_EQ(h.u(1), 300.0);
  EXPECT_EQ(h.u(2), 200.0);
  h.set_current_u(400.0);
  EXPECT_EQ(h.u(0), 400.0);
  EXPECT_EQ(h.u(1), 300.0);
  EXPECT_EQ(h.q(0), 4.0);
  EXPECT_EQ(h.q(2), 2.0);  // q(0) = 1 has left the window
}

}  // namespace
}  // namespace armloop::controller
