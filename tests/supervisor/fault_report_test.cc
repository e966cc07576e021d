#include "supervisor/fault_report.h"

#include <gtest/gtest.h>

namespace armloop::supervisor {
namespace {

// A two-joint record of steps [0, 100) whose joint-1 torque is `u1(step)`.
template <class Torque>
RunRecord two_joint_record(Torque u1) {
  RunRecord rec;
  rec.joint_count = 2;
  rec.steps_expected = 100;
  rec.controller = {"a", "b"};
  for (std::uint64_t k = 0; k < 100; ++k) {
    rec.steps.push_back({k, 0.002 * static_cast<double>(k), 0.0});
    JointRow r1, r2;
    r1.u = u1(k);
    rec.joints.push_back(r1);
    rec.joints.push_back(r2);
  }
  return rec;
}

TEST(FaultReport, PairsEachLossWithItsHandoverAndReturn) {
  RunRecord rec = two_joint_record([](std::uint64_t k) { return k < 40 ? 2.0 : 5.0; });
  rec.events = {{20, 0.04, kJointLostEvent, 17.0, 1},
                {40, 0.08, kHandoverEvent, 0.0, 1},
                {91, 0.182, kJointLiveEvent, 0.0, 1},
                {95, 0.19, kJointLostEvent, 92.0, 2}};
  RunConfig cfg;
  const std::vector<FaultEntry> f = fault_entries(cfg, rec);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].joint, 1);
  EXPECT_EQ(f[0].lost_step, 20u);
  EXPECT_EQ(f[0].detect_periods(), 3u);
  EXPECT_EQ(f[0].handover_step, 40u);
  EXPECT_EQ(f[0].live_step, 91u);
  ASSERT_TRUE(f[0].handover_jump);
  EXPECT_DOUBLE_EQ(*f[0].handover_jump, 3.0);  // |u(40) − u(39)|
  EXPECT_FALSE(f[0].scripted);
  EXPECT_EQ(f[1].joint, 2);
  EXPECT_FALSE(f[1].handover_step);  // never back
  EXPECT_FALSE(f[1].live_step);
}

TEST(FaultReport, ALossAfterAScriptedKillOfThatJointIsScripted) {
  RunRecord rec = two_joint_record([](std::uint64_t) { return 0.0; });
  rec.events = {{30, 0.06, kJointLostEvent, 27.0, 1}, {60, 0.12, kJointLostEvent, 57.0, 2}};
  RunConfig cfg;
  FaultSpec kill;
  kill.kind = FaultSpec::Kind::kKillController;
  kill.joint = 1;
  kill.step = 25;
  FaultSpec corrupt;  // bad commands are refused, never a loss: not a cause
  corrupt.kind = FaultSpec::Kind::kCorruptCommands;
  corrupt.joint = 2;
  corrupt.step = 10;
  cfg.fault_script = {kill, corrupt};
  const std::vector<FaultEntry> f = fault_entries(cfg, rec);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(f[0].scripted);
  EXPECT_FALSE(f[1].scripted);
}

TEST(FaultReport, HandoverTorqueStepUnknownWhenTheStepBeforeIsMissing) {
  RunRecord rec = two_joint_record([](std::uint64_t k) { return k < 40 ? 2.0 : 5.0; });
  // Drop step 39 from the record (a state lost in flight).
  rec.steps.erase(rec.steps.begin() + 39);
  rec.joints.erase(rec.joints.begin() + 78, rec.joints.begin() + 80);
  rec.events = {{20, 0.04, kJointLostEvent, 17.0, 1}, {40, 0.08, kHandoverEvent, 0.0, 1}};
  RunConfig cfg;
  const std::vector<FaultEntry> f = fault_entries(cfg, rec);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].handover_step, 40u);
  EXPECT_FALSE(f[0].handover_jump);
}

TEST(FaultReport, KnowsItsEventKinds) {
  EXPECT_TRUE(is_fault_event(kJointLostEvent));
  EXPECT_TRUE(is_fault_event(kHandoverEvent));
  EXPECT_TRUE(is_fault_event(kJointLiveEvent));
  EXPECT_FALSE(is_fault_event("payload"));
}

}  // namespace
}  // namespace armloop::supervisor
