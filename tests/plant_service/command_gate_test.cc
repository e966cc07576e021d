// CommandGate: every kind of bad command is refused and counted under its reason; good ones pass,
// from the writer the ownership handshake assigned the joint to, and from no other.
#include "plant_service/command_gate.h"

#include "common/errors.h"

#include <gtest/gtest.h>

#include <limits>

namespace armloop::plant {
namespace {

constexpr std::uint64_t kRun = 42, kOwner = 7, kIntruder = 8;

// A gate whose joints 1..n are all owned by `owner` (the handshake done).
CommandGate owned_gate(int joints, std::optional<double> limit, bool freerun,
                       std::uint64_t owner = kOwner) {
  CommandGate g(joints, kRun, limit, freerun);
  for (int j = 1; j <= joints; ++j) g.assign(j, owner);
  return g;
}

TEST(CommandGateTest, LockstepAcceptsOnlyTheCurrentStepFromTheOwner) {
  CommandGate g(2, kRun, std::nullopt, false);
  g.assign(1, kOwner);
  g.assign(2, kIntruder);  // (the names are the test's: joint 2's owner is the other writer)
  EXPECT_EQ(g.check(kRun, 1, 5, 10.0, kOwner, 5), Rejection::kNone);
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
  EXPECT_EQ(g.check(kRun, 2, 5, 10.0, kIntruder, 5), Rejection::kNone);  // joint 2's owner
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
  CommandGate g = owned_gate(2, std::nullopt, false);
  EXPECT_EQ(g.check(kRun, 2, 0, 1.0, kOwner, 0, 1), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 1, 0, 1.0, kOwner, 0, 1), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 3, 0, 1.0, kOwner, 0, 1), Rejection::kJoint);  // range first
  EXPECT_EQ(g.check(kRun, 2, 0, 1.0, kOwner, 0, 2), Rejection::kNone);
}

TEST(CommandGateTest, NoCommandPassesBeforeTheHandshakeNamedAnOwner) {
  CommandGate g(2, kRun, std::nullopt, true);
  // The first writer to answer does not own the joint (issue 17: an intruder did).
  EXPECT_EQ(g.check(kRun, 1, 0, 1.0, kIntruder, 0), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 1, 0, 1.0, kOwner, 0), Rejection::kForeignWriter);
  EXPECT_FALSE(g.owner(1).has_value());
  g.assign(1, kOwner);
  EXPECT_EQ(g.owner(1), kOwner);
  EXPECT_EQ(g.check(kRun, 1, 1, 1.0, kIntruder, 1), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 1, 1, 1.0, kOwner, 1), Rejection::kNone);
  EXPECT_EQ(g.count(Rejection::kForeignWriter), 3u);
  g.assign(3, kOwner);  // out of range: ignored
  EXPECT_FALSE(g.owner(3).has_value());
  g.unassign(1);
  EXPECT_FALSE(g.owner(1).has_value());
  EXPECT_EQ(g.check(kRun, 1, 2, 1.0, kOwner, 2), Rejection::kForeignWriter);
}

TEST(CommandGateTest, AJointPassesOnlyToTheWriterTheHandshakeNamesNext) {
  CommandGate g = owned_gate(2, std::nullopt, true);
  EXPECT_EQ(g.check(kRun, 1, 0, 1.0, kOwner, 0), Rejection::kNone);
  // The owner's controller was lost and restarted (a new writer): until the supervisor assigns
  // the joint to it, its commands are refused, and the old owner's (if it returns) still pass.
  constexpr std::uint64_t kRestarted = 9;
  EXPECT_EQ(g.check(kRun, 1, 2, 1.0, kRestarted, 2), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 1, 2, 1.0, kOwner, 2), Rejection::kNone);
  g.assign(1, kRestarted);
  EXPECT_EQ(g.check(kRun, 1, 3, 1.0, kRestarted, 3), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 4, 1.0, kOwner, 4), Rejection::kForeignWriter);
  EXPECT_EQ(g.check(kRun, 2, 4, 1.0, kOwner, 4), Rejection::kNone);  // joint 2 unchanged
}

TEST(CommandGateTest, TheScenarioLimitReplacesTheHardOne) {
  CommandGate g = owned_gate(1, 50.0, false);
  EXPECT_EQ(g.check(kRun, 1, 0, 50.0, kOwner, 0), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 0, -50.5, kOwner, 0), Rejection::kOverLimit);
  CommandGate h = owned_gate(1, std::nullopt, false);
  EXPECT_EQ(h.check(kRun, 1, 0, 0.9e6, kOwner, 0), Rejection::kNone);
  EXPECT_EQ(h.check(kRun, 1, 0, 1.1e6, kOwner, 0), Rejection::kOverLimit);
}

TEST(CommandGateTest, EachJointHasItsOwnLimit) {
  CommandGate g(2, kRun, std::vector<std::optional<double>>{std::nullopt, 5.0}, false);
  g.assign(1, kOwner);
  g.assign(2, kOwner);
  EXPECT_EQ(g.check(kRun, 1, 0, 10.0, kOwner, 0), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 2, 0, 10.0, kOwner, 0), Rejection::kOverLimit);
  EXPECT_EQ(g.check(kRun, 2, 0, -5.0, kOwner, 0), Rejection::kNone);
  EXPECT_THROW(CommandGate(2, kRun, std::vector<std::optional<double>>{5.0}, false), ConfigError);
}

TEST(CommandGateTest, FreerunTakesLateAnswersButNeverOlderThanTheLastApplied) {
  CommandGate g = owned_gate(1, std::nullopt, true);
  EXPECT_EQ(g.check(kRun, 1, 3, 1.0, kOwner, 5), Rejection::kNone);  // late answer: fine
  EXPECT_EQ(g.check(kRun, 1, 5, 1.0, kOwner, 5), Rejection::kNone);
  EXPECT_EQ(g.check(kRun, 1, 4, 1.0, kOwner, 6), Rejection::kStale);  // older than step 5
  EXPECT_EQ(g.check(kRun, 1, 7, 1.0, kOwner, 6), Rejection::kFuture);
  EXPECT_STREQ(rejection_name(Rejection::kForeignWriter), "foreign_writer");
}

}  // namespace
}  // namespace armloop::plant
