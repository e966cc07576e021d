#include "controller_service/sliding_mode.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armloop::controller {
namespace {

constexpr double kDelta = 1e-2;  // δ of section V

TEST(VDeltaTest, IsZeroAtZeroAndHalfAtDelta) {
  EXPECT_EQ(v_delta(0.0, kDelta), 0.0);
  // v_δ(δ) = δ / (δ + δ) = 1/2.
  EXPECT_DOUBLE_EQ(v_delta(kDelta, kDelta), 0.5);
  EXPECT_DOUBLE_EQ(v_delta(-kDelta, kDelta), -0.5);
}

TEST(VDeltaTest, IsOddAndBoundedByOne) {
  for (double s : {1e-6, 3e-3, 0.2, 1.0, 47.0, 1e6}) {
    EXPECT_EQ(v_delta(-s, kDelta), -v_delta(s, kDelta)) << "S = " << s;
    EXPECT_GT(v_delta(s, kDelta), 0.0) << "S = " << s;
    EXPECT_LT(v_delta(s, kDelta), 1.0) << "S = " << s;
  }
  // Far from 0 it approaches sign(S): v_δ(100) = 100 / 100.01.
  EXPECT_NEAR(v_delta(100.0, kDelta), 100.0 / 100.01, 1e-15);
  // For |S| > δ/ε the quotient rounds to exactly ±1 in double precision, never beyond.
  EXPECT_LE(v_delta(1e300, kDelta), 1.0);
  EXPECT_GE(v_delta(-1e300, kDelta), -1.0);
}

TEST(VDeltaTest, DerivativeMatchesACentralFiniteDifference) {
  // Central difference with h = 1e-7, well inside |S| for every S below (the kink at 0 is never
  // straddled): truncation h²/6 |v'''| = h² δ / (|S| + δ)⁴ <= 7e-9 (S = ±1e-3, v' = 83) and
  // round-off ε/h ~ 2e-9, against |v'| >= 1.1e-3 (S = 3): relative <= 2e-6, tolerance 1e-5.
  for (double s : {-2.0, -0.3, -0.01, -1e-3, 1e-3, 0.005, 0.2, 3.0}) {
    constexpr double h = 1e-7;
    const double fd = (v_delta(s + h, kDelta) - v_delta(s - h, kDelta)) / (2.0 * h);
    const double analytic = v_delta_derivative(s, kDelta);
    EXPECT_NEAR(analytic, fd, 1e-5 * std::abs(analytic)) << "S = " << s;
  }
  // At S = 0 both one-sided slopes are 1/δ; the difference quotient is exactly 1/(h + δ), so with
  // h = 1e-10 it is within a relative h/δ = 1e-8 of 1/δ.
  constexpr double h = 1e-10;
  const double fd0 = (v_delta(h, kDelta) - v_delta(-h, kDelta)) / (2.0 * h);
  EXPECT_DOUBLE_EQ(v_delta_derivative(0.0, kDelta), 1.0 / kDelta);
  EXPECT_NEAR(v_delta_derivative(0.0, kDelta), fd0, 1e-7 / kDelta);
}

TEST(LogSigmoidTest, ValuesAndSymmetry) {
  EXPECT_EQ(log_sigmoid(0.0), 0.5);
  // σ(2) = 1 / (1 + e^-2) = 0.8807970779778823.
  EXPECT_NEAR(log_sigmoid(2.0), 0.8807970779778823, 1e-15);
  for (double x : {0.1, 1.0, 4.0, 20.0}) {
    EXPECT_NEAR(log_sigmoid(x) + log_sigmoid(-x), 1.0, 1e-15) << "x = " << x;
  }
  EXPECT_EQ(log_sigmoid_derivative(0.0), 0.25);
}

TEST(LogSigmoidTest, DerivativeMatchesACentralFiniteDifference) {
  // h = 1e-6: truncation h²/6 |f'''| <= 1e-13, round-off ε/h ~ 1e-10; f' >= 4.5e-5 on [-10, 10],
  // so an absolute 1e-9 is a relative error below 3e-5 at worst and ~4e-9 near 0.
  for (double x : {-10.0, -3.0, -0.7, 0.0, 0.4, 2.5, 10.0}) {
    constexpr double h = 1e-6;
    const double fd = (log_sigmoid(x + h) - log_sigmoid(x - h)) / (2.0 * h);
    EXPECT_NEAR(log_sigmoid_derivative(x), fd, 1e-9) << "x = " << x;
  }
}

TEST(SlidingSurfaceTest, FirstValueIsLambdaTimesError) {
  SlidingSurface s(/*lambda=*/2.0, /*dt=*/0.01);
  // No previous error: ė = 0, S = λ e = 2 · 0.3 = 0.6.
  EXPECT_DOUBLE_EQ(s.update(0.3), 0.6);
  EXPECT_DOUBLE_EQ(s.value(), 0.6);
}

TEST(SlidingSurfaceTest, LaterValuesUseTheBackwardDifference) {
  SlidingSurface s(/*lambda=*/2.0, /*dt=*/0.01);
  s.update(0.3);
  // ė = (0.5 - 0.3) / 0.01 = 20; S = 20 + 2 · 0.5 = 21.
  EXPECT_NEAR(s.update(0.5), 21.0, 1e-12);
  // ė = (0.45 - 0.5) / 0.01 = -5; S = -5 + 2 · 0.45 = -4.1.
  EXPECT_NEAR(s.update(0.45), -4.1, 1e-12);
  EXPECT_NEAR(s.value(), -4.1, 1e-12);
}

TEST(SlidingSurfaceTest, ResetForgetsThePreviousError) {
  SlidingSurface s(/*lambda=*/2.0, /*dt=*/0.01);
  s.update(0.3);
  s.update(0.5);
  s.reset();
  EXPECT_EQ(s.value(), 0.0);
  // First value again: ė = 0, S = 2 · 0.1.
  EXPECT_DOUBLE_EQ(s.update(0.1), 0.2);
}

}  // namespace
}  // namespace armloop::controller
