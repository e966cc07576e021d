// CommandGate: every kind of bad command is refused and counted under its reason; good ones pass
// and make their writer the joint's owner.
#include "plant_service/command_gate.h"

#include <gtest/gtest.h>

#include <limits>

namespace armloop::plant {
namespace {

constexpr std::uint64_t kRun = 42, kOwner = 7, kIntruder = 8;

TEST(CommandGateTest, LockstepAcceptsOnlyTheCurrentStepFromTheOwner) {
  CommandGate g(2, kRun, std::nullopt, false);
  EXPECT_EQ(g.check(kRun, 1, 5, 10.0, kOwner, 5), Rejection::kNone);  // kOwner owns joint 1
  EXPECT_EQ(g.check(kRun + 1, 1, 5, 10.0, kOwner, 5), Rejection::kWrongRun);
  EXPECT_EQ(g.check(kRun, 0, 5, 10.0, kOwner, 5), Rejection::kJoint);
  EXPECT_EQ(g.check(kRun, 3, 5, 10.0, kOwner, 5), Rejection::kJoint);
  EXPECT_EQ(g.check(kRun, 1, 5, std::numeric_limits<double>::quiet_NaN(), kOwner, 5),
            Rejection::kNonFinite);
  EXPECT_EQ(g.check(kRun, 1, 5, -std::numeric_limits<double>::infinity(), kOwner, 5),
            Rejection::kNonFinite);
  EXPECT_EQ(g.check(kRun, 1, 5, 1e300, kOwner, 5), Rejection::kOverLimit);
  EXPECT_EQ(g.check(kRun, 1, 4, 10.0, kOwner, 5), Rejection::kStale);
  EXPECT_EQ(g.check(kRun, 1, 6, 10.0, kOwner, 5), Rejection::kFuture);
  EXPECT_EQ(g.check(kRun, 1, 5, 10.0, kIntruder, 5), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 2, 5, 10.0, kIntruder, 5), Rejection::kNone);  // first for joint 2
  EXPECT_EQ(g.check(kRun, 2, 6, 10.0, kOwner, 6), Rejection::kForeignWriter);
  EXPECT_EQ(g.total(), 10u);
  for (Rejection r : {Rejection::kJoint, Rejection::kNonFinite, Rejection::kForeignWriter}) {
    EXPECT_EQ(g.count(r), 2u) << rejection_name(r);
  }
  for (Rejection r :
       {Rejection::kWrongRun, Rejection::kOverLimit, Rejection::kStale, Rejection::kFuture}) {
    EXPECT_EQ(g.count(r), 1u) << rejection_name(r);
  }
}

TEST(CommandGateTest, AJointsCommandInAnotherJointsPartitionIsAForeignWriters) {
  CommandGate g(2, kRun, std::nullopt, false);
  EXPECT_EQ(g.check(kRun, 2, 0, 1.0, kIntruder, 0, 1), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 1, 0, 1.0, kOwner, 0, 1), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 3, 0, 1.0, kOwner, 0, 1), Rejection::kJoint);  // range first
  // Joint 2 is still free: the refused sample did not make its writer the owner.
  EXPECT_EQ(g.check(kRun, 2, 0, 1.0, kOwner + 5, 0, 2), Rejection::kNone);
}

TEST(CommandGateTest, AReleasedJointPassesToItsNextWriter) {
  CommandGate g(2, kRun, std::nullopt, true);
  EXPECT_EQ(g.check(kRun, 1, 0, 1.0, kOwner, 0), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 1, 1.0, kIntruder, 1), Rejection::kForeignWriter);
  g.release(1);  // the owner was lost (safe hold)
  EXPECT_EQ(g.check(kRun, 1, 2, 1.0, kIntruder, 2), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 3, 1.0, kOwner, 3), Rejection::kForeignWriter);
}

TEST(CommandGateTest, TheScenarioLimitReplacesTheHardOne) {
  CommandGate g(1, kRun, 50.0, false);
  EXPECT_EQ(g.check(kRun, 1, 0, 50.0, kOwner, 0), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 0, -50.5, kOwner, 0), Rejection::kOverLimit);
  CommandGate h(1, kRun, std::nullopt, false);
  EXPECT_EQ(h.check(kRun, 1, 0, 0.9e6, kOwner, 0), Rejection::kNone);
  EXPECT_EQ(h.check(kRun, 1, 0, 1.1e6, kOwner, 0), Rejection::kOverLimit);
}

TEST(CommandGateTest, FreerunTakesLateAnswersButNeverOlderThanTheLastApplied) {
  CommandGate g(1, kRun, std::nullopt, true);
  EXPECT_EQ(g.check(kRun, 1, 3, 1.0, kOwner, 5), Rejection::kNone);  // late answer: fine
  EXPECT_EQ(g.check(kRun, 1, 5, 1.0, kOwner, 5), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 4, 1.0, kOwner, 6), Rejection::kStale);  // older than step 5
  EXPECT_EQ(g.check(kRun, 1, 7, 1.0, kOwner, 6), Rejection::kFuture);
  EXPECT_STREQ(rejection_name(Rejection::kForeignWriter), "foreign_writer");
}

}  // namespace
}  // namespace armloop::plant
