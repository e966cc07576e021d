#include "supervisor/verdict.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armloop::supervisor {
namespace {

// A two-joint run of 100 steps that went well, judged against `cfg.expect`.
struct JudgedRun {
  RunConfig cfg;
  RunRecord rec;
  RunMetrics metrics;
  RunTiming timing;
  RunEnd end;

  JudgedRun() {
    cfg.steps = 100;
    cfg.expect.joints.resize(2);
    rec.joint_count = 2;
    rec.steps_expected = 100;
    rec.controller = {"a", "a"};
    for (std::uint64_t k = 0; k < 100; ++k) {
      rec.steps.push_back({k, 0.002 * static_cast<double>(k), 0.0});
      rec.joints.resize(rec.joints.size() + 2);
    }
    for (int j = 1; j <= 2; ++j) {
      JointMetrics m;
      m.joint = j;
      m.max_abs_error_after_transient = 0.004 * j;
      m.rms_error = 0.002;
      m.max_abs_torque = 50;
      m.torque_total_variation = 300;
      metrics.joints.push_back(m);
    }
    metrics.events.push_back({0.1, 50, "payload", 8.0, 0.05, true});
  }
  Verdict judge() const { return judge_run(cfg, rec, metrics, timing, end); }
};

FaultSpec kill_of(int joint, std::uint64_t step) {
  FaultSpec f;
  f.kind = FaultSpec::Kind::kKillController;
  f.joint = joint;
  f.step = step;
  return f;
}

TEST(Verdict, ARunWithNothingWrongIsOkAndExitsZero) {
  const Verdict v = JudgedRun().judge();
  EXPECT_EQ(v.status, VerdictStatus::kOk);
  EXPECT_TRUE(v.problems.empty());
  EXPECT_EQ(v.line(), "ok");
  EXPECT_EQ(verdict_exit_code(v.status), 0);
}

TEST(Verdict, ExpectationsAreCheckedAndEachMissNamed) {
  JudgedRun run;
  run.cfg.expect.joints[0].max_error_after_transient_rad = 0.01;   // 0.004: met
  run.cfg.expect.joints[1].max_error_after_transient_rad = 0.005;  // 0.008: missed
  run.cfg.expect.joints[1].max_abs_torque_nm = 40;                 // 50: missed
  run.cfg.expect.settle_within_s = {0.1};                          // 0.05: met
  const Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kFailedExpectations);
  EXPECT_EQ(verdict_exit_code(v.status), 1);
  ASSERT_EQ(v.expectations.size(), 4u);
  EXPECT_TRUE(v.expectations[0].met);
  EXPECT_FALSE(v.expectations[1].met);
  EXPECT_EQ(v.expectations[1].joint, 2);
  ASSERT_EQ(v.problems.size(), 2u);
  EXPECT_EQ(v.problems[0], "expected joint 2 max_error_after_transient_rad 0.008 > 0.005");
  EXPECT_EQ(v.problems[1], "expected joint 2 max_abs_torque_nm 50 > 40");
  EXPECT_TRUE(v.expectations[3].met);
  EXPECT_EQ(v.expectations[3].event, 1);
}

TEST(Verdict, AnEventThatNeverSettledOrWasNeverReachedMissesItsBound) {
  JudgedRun run;
  run.metrics.events[0].settle_time_s.reset();
  run.cfg.expect.settle_within_s = {0.1, 0.2};  // the second event is beyond the record
  const Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kFailedExpectations);
  ASSERT_EQ(v.problems.size(), 2u);
  EXPECT_EQ(v.problems[0], "expected event 1 settle_within_s: never (bound 0.1)");
  EXPECT_EQ(v.problems[1], "expected event 2 settle_within_s: never (bound 0.2)");
}

TEST(Verdict, ANonFiniteMetricNeverMeetsItsBound) {
  JudgedRun run;
  run.metrics.joints[0].rms_error = std::nan("");
  run.cfg.expect.joints[0].rms_error_rad = 1e9;
  EXPECT_EQ(run.judge().status, VerdictStatus::kFailedExpectations);
}

TEST(Verdict, AnUnscriptedLossIsDegraded) {
  JudgedRun run;
  run.rec.events = {{20, 0.04, kJointLostEvent, 17.0, 1}};
  run.cfg.expect.allow_scripted_loss = true;  // allows scripted losses only
  const Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kDegraded);
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0], "joint 1 lost at step 20 without a scripted fault, not back by the end");
}

TEST(Verdict, AScriptedLossIsDegradedUnlessTheScenarioAllowsIt) {
  JudgedRun run;
  run.cfg.fault_script = {kill_of(2, 15)};
  run.rec.events = {{20, 0.04, kJointLostEvent, 17.0, 2}, {60, 0.12, kJointLiveEvent, 0.0, 2}};
  Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kDegraded);
  EXPECT_EQ(v.problems.at(0),
            "joint 2 lost at step 20 (scripted fault), back at step 60 "
            "(expect.allow_scripted_loss is not set)");
  run.cfg.expect.allow_scripted_loss = true;
  v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kOk);
  EXPECT_EQ(v.allowed.at(0), "joint 2 lost at step 20 (scripted fault), back at step 60");
}

TEST(Verdict, LostSamplesBeyondTheAllowanceAreDegraded) {
  JudgedRun run;
  run.rec.samples_lost = 3;
  EXPECT_EQ(run.judge().status, VerdictStatus::kDegraded);
  EXPECT_EQ(run.judge().problems.at(0), "3 steps lost by the recorder (allowed 0)");
  run.cfg.expect.allowed_samples_lost = 3;
  EXPECT_EQ(run.judge().status, VerdictStatus::kOk);
}

TEST(Verdict, RefusedCommandsAreDegradedButStaleOnesAreTheDeadlinesBusiness) {
  JudgedRun run;
  run.rec.rejected = {{"stale", 40}, {"foreign_writer", 0}};
  EXPECT_EQ(run.judge().status, VerdictStatus::kOk);
  run.rec.rejected = {{"stale", 40}, {"foreign_writer", 12}, {"non_finite", 3}};
  Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kDegraded);
  EXPECT_EQ(v.problems.at(0), "the plant refused 15 commands (foreign_writer 12, non_finite 3)");
  run.cfg.expect.allow_refused_commands = true;
  v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kOk);
  EXPECT_EQ(v.allowed.at(0), "the plant refused 15 commands (foreign_writer 12, non_finite 3)");
}

TEST(Verdict, AnotherWriterForAnOwnedJointIsDegradedWhateverTheScenarioAllows) {
  JudgedRun run;
  run.cfg.expect.allow_refused_commands = true;
  run.rec.rejected = {{"foreign_writer", 10000}};
  run.end.ownership = {
      "joint 1: 10000 commands from writer 01.0f.aa|0.0.1.3, which does not own it"};
  const Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kDegraded);
  EXPECT_EQ(v.allowed.at(0), "the plant refused 10000 commands (foreign_writer 10000)");
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0], run.end.ownership[0]);
  EXPECT_EQ(verdict_exit_code(v.status), 1);
}

TEST(Verdict, MissedDeadlinesOverTheShareAreDegraded) {
  JudgedRun run;
  run.timing.loop = LoopTiming{};
  run.timing.loop->missed_deadlines = 5;  // 5 % of 100 steps: at the default bound
  EXPECT_EQ(run.judge().status, VerdictStatus::kOk);
  run.timing.loop->missed_deadlines = 6;
  EXPECT_EQ(run.judge().status, VerdictStatus::kDegraded);
  EXPECT_EQ(run.judge().problems.at(0), "6 missed deadlines in 100 steps (6.00% > 5.00%)");
}

TEST(Verdict, DivergenceComesFirstAndExitsThree) {
  JudgedRun run;
  run.rec.divergence = plant::Divergence{58, 3, true, -209.8};
  run.rec.samples_lost = 5;
  const Verdict v = run.judge();
  EXPECT_EQ(v.status, VerdictStatus::kDiverged);
  EXPECT_EQ(verdict_exit_code(v.status), 3);
  EXPECT_EQ(v.problems.at(0), "diverged: joint 3 at step 58: qdot = -209.8 rad/s (bound 200)");
  EXPECT_EQ(v.problems.size(), 2u);  // the lost samples are still listed
  ASSERT_TRUE(v.divergence);
  EXPECT_EQ(v.divergence->step, 58u);
}

TEST(Verdict, ARunThatEndedEarlyFailsAndAnInterruptedOneSaysSo) {
  JudgedRun run;
  run.end.failure = "the plant failed: no command from joint 2";
  EXPECT_EQ(run.judge().status, VerdictStatus::kFailed);
  EXPECT_EQ(run.judge().line(), "failed: the plant failed: no command from joint 2");
  run.end.interrupted = true;
  EXPECT_EQ(run.judge().status, VerdictStatus::kInterrupted);
  EXPECT_STREQ(verdict_name(VerdictStatus::kFailedExpectations), "failed_expectations");
}

}  // namespace
}  // namespace armloop::supervisor
