#include "controller_service/fixed_pid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"
#include "controller_service/pid_gains.h"

namespace armloop::controller {
namespace {

JointInput input(double q, double q_d) {
  JointInput in;
  in.q = q;
  in.q_d = q_d;
  in.q_d_next = q_d;
  return in;
}

TEST(FixedPidTest, AlignedAfterAResumeItsFirstTorqueIsThePlantsNow) {
  const PidGains k = triple_pole_gains(10.0, 20.0, 0.002);
  FixedPid pid(k);
  for (int i = 0; i < 50; ++i) pid.step(input(0.3 + 0.001 * i, 0.3));  // memory of another state
  pid.align(input(-0.5, 0.3), 37.5);
  EXPECT_NEAR(pid.step(input(-0.5, 0.3)).u, 37.5, 1e-9);
  EXPECT_NEAR(pid.step(input(-0.5, 0.3)).u, 37.5 + k[1] * -0.8, 1e-9);  // then eq. 3 again
}

TEST(FixedPidTest, AtItsTorqueLimitItStopsIntegrating) {
  const PidGains k = triple_pole_gains(10.0, 20.0, 0.002);
  FixedPid limited(k, 400.0);
  for (int i = 0; i < 100; ++i) limited.step(input(0.5, 0.3));  // |u| ≈ 2400 + the sum's
  // The sum held at its first step's: u = K1 ε + K2 ε (the first step integrates nothing more
  // once out), far less than the unlimited PID's K2 · 100 ε.
  EXPECT_NEAR(limited.step(input(0.5, 0.3)).u, k[0] * 0.2, 1e-6);
}

TEST(FixedPidTest, OutputIsGainsDotRegressor) {
  const PidGains k = triple_pole_gains(10.0, 20.0, 0.002);  // (-12000, -160, -300000)
  FixedPid pid(k);
  // ε = q - q_d: 0.01, 0.004, -0.002; h(k) = (ε, Σε, Δε) with Δε(0) = 0:
  //   h(0) = (0.01, 0.01, 0), h(1) = (0.004, 0.014, -0.006), h(2) = (-0.002, 0.012, -0.006).
  const double eps[] = {0.01, 0.004, -0.002};
  const PidLaw::Regressor h[] = {
      {0.01, 0.01, 0.0}, {0.004, 0.014, -0.006}, {-0.002, 0.012, -0.006}};
  for (int k_step = 0; k_step < 3; ++k_step) {
    const JointOutput out = pid.step(input(0.3 + eps[k_step], 0.3));
    // u = K·h, e.g. u(0) = -12000·0.01 - 160·0.01 = -121.6. The ε above carry the round-off of
    // (0.3 + ε) - 0.3 (~1e-17), amplified at most by |K3| = 3e5: 1e-9 N·m is ample.
    EXPECT_NEAR(out.u, k.dot(h[k_step]), 1e-9) << "k = " << k_step;
    EXPECT_EQ(out.k1, k[0]);
    EXPECT_EQ(out.k2, k[1]);
    EXPECT_EQ(out.k3, k[2]);
    EXPECT_TRUE(std::isnan(out.q_hat_next));  // no model
    EXPECT_FALSE(out.adaptation_active);
  }
  EXPECT_EQ(pid.guard_events(), 0u);
  EXPECT_EQ(pid.name(), "fixed_pid");
}

TEST(FixedPidTest, NonFiniteMeasurementRepeatsTheLastTorque) {
  const PidGains k(-2.0, -0.5, -8.0);
  FixedPid pid(k), reference(k);
  const double u0 = pid.step(input(0.5, 0.0)).u;  // h = (0.5, 0.5, 0): u = -1.25
  reference.step(input(0.5, 0.0));
  EXPECT_DOUBLE_EQ(u0, -1.25);
  const JointOutput guarded = pid.step(input(std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_EQ(guarded.u, u0);
  EXPECT_EQ(pid.guard_events(), 1u);
  // The skipped step left the PID state untouched: the next step matches a controller that never
  // saw the NaN (h = (0.25, 0.75, -0.25): u = -0.5 - 0.375 + 2 = 1.125).
  const double u1 = pid.step(input(0.25, 0.0)).u;
  EXPECT_EQ(u1, reference.step(input(0.25, 0.0)).u);
  EXPECT_DOUBLE_EQ(u1, 1.125);
  pid.step(input(0.0, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(pid.guard_events(), 2u);
}

TEST(FixedPidTest, RejectsNonFiniteGains) {
  EXPECT_THROW(FixedPid(PidGains(1.0, std::nan(""), 0.0)), ConfigError);
  EXPECT_THROW(FixedPid(PidGains(std::numeric_limits<double>::infinity(), 0.0, 0.0)), ConfigError);
}

}  // namespace
}  // namespace armloop::controller
