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

}  // namespace
}  // namespace armloop::controller
