#include "controller_service/pid_law.h"

#include <gtest/gtest.h>

namespace armloop::controller {
namespace {

TEST(PidLawTest, FirstStepHasNoDerivativeKick) {
  PidLaw pid;
  // k = 0: ε(-1) := ε(0), so Δε = 0 however large ε(0) is; the sum already includes ε(0).
  const PidLaw::Regressor& h = pid.advance(0.5);
  EXPECT_EQ(h, PidLaw::Regressor(0.5, 0.5, 0.0));
  EXPECT_EQ(pid.error_sum(), 0.5);
  EXPECT_EQ(pid.previous_error(), 0.5);
}

TEST(PidLawTest, SumIncludesTheCurrentErrorAndDeltaIsTheBackwardDifference) {
  PidLaw pid;
  pid.advance(0.5);
  // k = 1: h = (ε(1), ε(0) + ε(1), ε(1) - ε(0)) = (0.25, 0.75, -0.25).
  EXPECT_EQ(pid.advance(0.25), PidLaw::Regressor(0.25, 0.75, -0.25));
  // k = 2: h = (-0.125, 0.625, -0.375).
  EXPECT_EQ(pid.advance(-0.125), PidLaw::Regressor(-0.125, 0.625, -0.375));
  EXPECT_EQ(pid.regressor(), PidLaw::Regressor(-0.125, 0.625, -0.375));
  EXPECT_EQ(pid.error_sum(), 0.625);
  EXPECT_EQ(pid.previous_error(), -0.125);
}

TEST(PidLawTest, GainsDotRegressorIsEquationThree) {
  PidLaw pid;
  const PidGains k(-2.0, -0.5, -8.0);
  pid.advance(0.5);
  const PidLaw::Regressor& h = pid.advance(0.25);
  // u = K1 ε + K2 Σε + K3 Δε = -2·0.25 - 0.5·0.75 - 8·(-0.25) = -0.5 - 0.375 + 2 = 1.125.
  EXPECT_DOUBLE_EQ(k.dot(h), 1.125);
}

TEST(PidLawTest, RestoreResumesFromASavedState) {
  PidLaw pid;
  pid.restore(/*error_sum=*/2.0, /*previous_error=*/0.5);
  // Restored: no first-step special case; Δε = 0.75 - 0.5, Σ = 2 + 0.75.
  EXPECT_EQ(pid.advance(0.75), PidLaw::Regressor(0.75, 2.75, 0.25));
}

TEST(PidLawTest, AlignMakesTheNextTorqueTheGivenOneWithoutADerivativeKick) {
  PidLaw pid;
  pid.restore(/*error_sum=*/40.0, /*previous_error=*/-0.2);  // a stale checkpoint's memory
  const PidGains k(-12000.0, -160.0, -300000.0);
  pid.align(0.3, k, /*u_target=*/55.0);
  const PidLaw::Regressor& h = pid.advance(0.3);
  EXPECT_EQ(h[2], 0.0);  // no derivative kick
  EXPECT_NEAR(k.dot(h), 55.0, 1e-9);
}

TEST(PidLawTest, AlignWithoutAnIntegralGainLeavesTheSumAtZero) {
  PidLaw pid;
  pid.align(0.3, PidGains(-10.0, 0.0, -1.0), 55.0);
  EXPECT_EQ(pid.advance(0.3), PidLaw::Regressor(0.3, 0.0, 0.0));
}

TEST(PidLawTest, SaturateStopsIntegratingWhileTheTorqueIsBeyondTheLimitAndPushedOut) {
  const PidGains k(-100.0, -10.0, 0.0);
  PidLaw pid;
  pid.advance(1.0);  // u = -100 - 10 = -110, beyond 50, the integration pushing it out
  EXPECT_DOUBLE_EQ(pid.saturate(k, 50.0), -100.0);
  EXPECT_EQ(pid.error_sum(), 0.0);
  EXPECT_EQ(pid.regressor(), PidLaw::Regressor(1.0, 0.0, 0.0));
  pid.advance(1.0);
  EXPECT_DOUBLE_EQ(pid.saturate(k, 50.0), -100.0);  // still out: still no integration
  pid.advance(-0.2);                                // u = 20 + 2 = 22: within the limit, integrated
  EXPECT_DOUBLE_EQ(pid.saturate(k, 50.0), -100.0 * -0.2 - 10.0 * -0.2 + 0.0);
  EXPECT_DOUBLE_EQ(pid.error_sum(), -0.2);
}

TEST(PidLawTest, SaturateKeepsAnIntegrationThatPullsBackTowardsTheLimit) {
  const PidGains k(-100.0, -10.0, 0.0);
  PidLaw pid;
  pid.restore(/*error_sum=*/-20.0, /*previous_error=*/0.0);  // integral share +200
  pid.advance(0.5);  // u = -50 + 195 = 145 beyond 50; this step's integration (-5) pulls back
  EXPECT_DOUBLE_EQ(pid.saturate(k, 50.0), -50.0 - 10.0 * -19.5);
  EXPECT_DOUBLE_EQ(pid.error_sum(), -19.5);
  PidLaw unlimited;
  unlimited.advance(1.0);
  EXPECT_DOUBLE_EQ(unlimited.saturate(k, std::nullopt), -110.0);  // no limit: eq. 3 as is
}

// With a feed-forward beside it (neuro_ff), the limit is on the sum: the same PID torque is
// within the limit alone and beyond it with the offset, and only then stops integrating.
TEST(PidLawTest, SaturateLimitsTheSumWithAnOffset) {
  const PidGains k(-100.0, -10.0, 0.0);
  PidLaw alone, beside;
  alone.advance(0.2);  // u = -20 - 2 = -22
  beside.advance(0.2);
  EXPECT_DOUBLE_EQ(alone.saturate(k, 50.0, 0.0), -22.0);     // within 50: integrated
  EXPECT_DOUBLE_EQ(beside.saturate(k, 50.0, -40.0), -20.0);  // -62 beyond 50: not integrated
  EXPECT_DOUBLE_EQ(alone.error_sum(), 0.2);
  EXPECT_DOUBLE_EQ(beside.error_sum(), 0.0);
  PidLaw pulled;
  pulled.advance(0.2);  // the offset +40 takes the sum to 18: within, integrated
  EXPECT_DOUBLE_EQ(pulled.saturate(k, 50.0, 40.0), -22.0);
  EXPECT_DOUBLE_EQ(pulled.error_sum(), 0.2);
}

}  // namespace
}  // namespace armloop::controller
