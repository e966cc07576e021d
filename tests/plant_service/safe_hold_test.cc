// SafeHold: detection of a lost joint (free-run by the age of its newest command, lockstep by the
// node's timeout), each fallback's torque, and the bumpless ramp back to the controller.
#include "plant_service/safe_hold.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"

namespace armloop::plant {
namespace {

SafeHoldParams params(Fallback f, int n = 2) {
  SafeHoldParams p;
  p.fallback = f;
  p.brake_damping = JointVector::Constant(n, 100.0);
  p.hold_max_steps = 10;
  p.loss_after_steps = 3;
  p.ramp_steps = 4;
  p.torque_limits = JointVector::Constant(n, 200.0);
  return p;
}

JointVector rates(double a, double b) {
  JointVector v(2);
  v << a, b;
  return v;
}

TEST(SafeHoldTest, FreerunDetectsALostJointAfterThreeQuietPeriods) {
  SafeHold h(params(Fallback::kBrake), 2, true);
  JointVector tau;
  for (std::uint64_t k = 0; k < 10; ++k) {
    h.command(1, k, 5.0);              // joint 2 answers every period
    if (k <= 4) h.command(0, k, 7.0);  // joint 1 answers steps 0..4, then falls silent
    const std::uint32_t changed = h.apply(k, rates(0.5, 0.0), tau);
    if (k < 7) {
      EXPECT_EQ(h.mode(0), JointMode::kLive) << k;
      EXPECT_DOUBLE_EQ(tau[0], 7.0);
      EXPECT_EQ(changed, 0u);
    } else if (k == 7) {  // newest command answers step 4: 3 periods old
      EXPECT_EQ(h.mode(0), JointMode::kLost);
      EXPECT_EQ(changed, 1u);
      EXPECT_EQ(h.lost_at(0), 7u);
      EXPECT_EQ(h.last_command_step(0), 4u);
    }
    if (k >= 7) {
      EXPECT_DOUBLE_EQ(tau[0], -100.0 * 0.5);  // brake: −K_d q̇
    }
    EXPECT_DOUBLE_EQ(tau[1], 5.0);
  }
  EXPECT_EQ(h.hold_mask(), 1u);
  EXPECT_EQ(h.losses(0), 1u);
  EXPECT_EQ(h.losses(1), 0u);
}

TEST(SafeHoldTest, FreerunToleratesCommandsUpToTwoPeriodsLate) {
  SafeHold h(params(Fallback::kBrake), 2, true);
  JointVector tau;
  for (std::uint64_t k = 0; k < 50; ++k) {
    if (k >= 2) h.command(0, k - 2, static_cast<double>(k));  // always two periods behind
    h.command(1, k, 1.0);
    h.apply(k, rates(0, 0), tau);
    EXPECT_EQ(h.mode(0), JointMode::kLive) << k;
  }
}

TEST(SafeHoldTest, HoldKeepsTheLastTorqueForABoundedTimeThenBrakes) {
  SafeHold h(params(Fallback::kHold), 2, false);
  JointVector tau;
  h.command(0, 0, 42.0);
  h.command(1, 0, 1.0);
  h.apply(0, rates(0.2, 0), tau);
  for (std::uint64_t k = 1; k < 30; ++k) {
    if (k == 1) h.lose(0, 1);
    h.command(1, k, 1.0);
    h.apply(k, rates(0.2, 0), tau);
    if (k < 11) {
      EXPECT_DOUBLE_EQ(tau[0], 42.0) << k;
    } else {
      EXPECT_DOUBLE_EQ(tau[0], -20.0) << k;  // after hold_max_steps = 10: brake
    }
  }
}

TEST(SafeHoldTest, ALockstepLossIsReportedByTheNextApply) {
  SafeHold h(params(Fallback::kBrake), 2, false);
  JointVector tau;
  h.command(0, 0, 1.0);
  h.command(1, 0, 1.0);
  EXPECT_EQ(h.apply(0, rates(0, 0), tau), 0u);
  h.lose(1, 1);
  EXPECT_EQ(h.apply(1, rates(0, 0), tau), 2u);  // joint 2 changed: lost
  EXPECT_EQ(h.apply(2, rates(0, 0), tau), 0u);
}

TEST(SafeHoldTest, ZeroAppliesNoTorque) {
  SafeHold h(params(Fallback::kZero), 2, false);
  JointVector tau;
  h.command(0, 0, 42.0);
  h.apply(0, rates(0.2, 0), tau);
  h.lose(0, 1);
  h.apply(1, rates(0.2, 0), tau);
  EXPECT_EQ(tau[0], 0.0);
}

TEST(SafeHoldTest, TheHandoverRampsLinearlyFromFallbackToController) {
  SafeHold h(params(Fallback::kZero), 2, false);
  JointVector tau;
  h.lose(0, 0);
  h.apply(0, rates(0, 0), tau);
  EXPECT_EQ(h.hold_mask(), 1u);
  // The controller returns at step 1 with 100 N·m: 4 ramp steps of 20, 40, 60, 80, then 100.
  const double expected[] = {20.0, 40.0, 60.0, 80.0, 100.0, 100.0};
  for (std::uint64_t k = 1; k <= 6; ++k) {
    h.command(0, k, 100.0);
    h.apply(k, rates(0, 0), tau);
    EXPECT_NEAR(tau[0], expected[k - 1], 1e-12) << k;
    EXPECT_EQ(h.mode(0), k < 5 ? JointMode::kHandover : JointMode::kLive) << k;
  }
  EXPECT_EQ(h.hold_mask(), 0u);
}

TEST(SafeHoldTest, TheRampStartsFromTheTorqueAppliedBeforeIt) {
  // hold_max_steps = 10: the hold runs out at the very step the controller returns; the ramp
  // still starts from the held torque, not from the brake it would have switched to.
  SafeHold h(params(Fallback::kHold), 2, false);
  JointVector tau;
  h.command(0, 0, 100.0);
  h.apply(0, rates(1.0, 0), tau);
  h.lose(0, 1);
  for (std::uint64_t k = 1; k < 11; ++k) h.apply(k, rates(1.0, 0), tau);
  EXPECT_DOUBLE_EQ(tau[0], 100.0);
  h.command(0, 11, 0.0);
  h.apply(11, rates(1.0, 0), tau);
  EXPECT_NEAR(tau[0], 100.0 - 100.0 / 5.0, 1e-12);  // one fifth of the way to 0
}

TEST(SafeHoldTest, FreerunResumesOnlyOnACommandNewerThanTheLoss) {
  SafeHold h(params(Fallback::kZero), 2, true);
  JointVector tau;
  h.command(0, 0, 9.0);
  for (std::uint64_t k = 0; k < 4; ++k) h.apply(k, rates(0, 0), tau);
  ASSERT_EQ(h.mode(0), JointMode::kLost);
  h.command(0, 3, 9.0);  // a restarted controller answers the current step
  h.apply(4, rates(0, 0), tau);
  EXPECT_EQ(h.mode(0), JointMode::kHandover);
}

TEST(SafeHoldTest, TorquesStayFiniteAndWithinTheLimit) {
  SafeHold h(params(Fallback::kBrake), 2, false);
  JointVector tau;
  h.lose(0, 0);
  h.lose(1, 0);
  h.apply(0, rates(std::numeric_limits<double>::quiet_NaN(), 1e9), tau);
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(tau[1], -200.0);
}

TEST(SafeHoldTest, LiveJointsGetTheCommandBitForBit) {
  SafeHold h(params(Fallback::kBrake), 2, false);
  JointVector tau;
  const double u = 0.1 + 0.2;  // not representable exactly: must pass unchanged
  h.command(0, 0, u);
  h.command(1, 0, -u);
  h.apply(0, rates(1, 1), tau);
  EXPECT_EQ(tau[0], u);
  EXPECT_EQ(tau[1], -u);
}

TEST(SafeHoldTest, RejectsBadParameters) {
  SafeHoldParams p = params(Fallback::kBrake);
  p.brake_damping = JointVector::Constant(3, 1.0);
  EXPECT_THROW(SafeHold(p, 2, true), ConfigError);
  p = params(Fallback::kBrake);
  p.brake_damping[1] = -1.0;
  EXPECT_THROW(SafeHold(p, 2, true), ConfigError);
  p = params(Fallback::kBrake);
  p.loss_after_steps = 0;
  EXPECT_THROW(SafeHold(p, 2, true), ConfigError);
}

}  // namespace
}  // namespace armloop::plant
