// StepRecorder: the record the supervisor makes of a distributed run's samples — the rows, the
// plant's gate replayed, which steps are complete or excused, the fault events, samples_lost —
// handed on step by step to a sink (here a RecordCollector) from a window of steps in flight.
#include "supervisor/step_recorder.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <tuple>

#include "common/errors.h"
#include "supervisor/fault_report.h"
#include "tests/common/allocation_counter.h"

namespace armloop::supervisor {
namespace {

constexpr std::uint64_t kRun = 42, kOwner = 7, kIntruder = 9;
constexpr double kDt = 0.002, kLimit = 5.0;

RecorderSpec spec(std::uint64_t steps, int joints) {
  RecorderSpec s;
  s.steps = steps;
  s.joints = joints;
  s.dt = kDt;
  s.loss_after_steps = 3;  // the detection window: states k + 1 .. k + 5
  s.torque_limits.assign(static_cast<std::size_t>(joints), kLimit);
  s.run_id = kRun;
  return s;
}

// Each value of a sample tells what it is, of which step and joint (0-based).
double value(double base, std::uint64_t k, int j) {
  return base + static_cast<double>(k) + 0.1 * static_cast<double>(j);
}
double q_true(std::uint64_t k, int j) { return value(1.0, k, j); }
double qdot_true(std::uint64_t k, int j) { return value(2.0, k, j); }
double q_meas(std::uint64_t k, int j) { return value(3.0, k, j); }
double qdot_meas(std::uint64_t k, int j) { return value(4.0, k, j); }
double torque_prev(std::uint64_t k, int j) { return value(-4.0, k, j) / 8.0; }  // over k − 1
double q_hat(std::uint64_t k, int j) { return value(10.0, k, j); }
double payload(std::uint64_t k) { return 0.5 * static_cast<double>(k); }

// PlantState k of run `run`; joint j's newest applied command answered step k − 1.
msg::PlantState state(std::uint64_t k, std::uint32_t hold = 0, std::uint32_t lost = 0,
                      std::uint64_t run = kRun) {
  msg::PlantState s;
  s.run_id(run);
  s.step(static_cast<std::uint32_t>(k));
  s.time(static_cast<double>(k) * kDt);
  for (int j = 0; j < kMaxJoints; ++j) {
    const auto u = static_cast<std::size_t>(j);
    s.q_true()[u] = q_true(k, j);
    s.qdot_true()[u] = qdot_true(k, j);
    s.q()[u] = q_meas(k, j);
    s.qdot()[u] = qdot_meas(k, j);
    s.torque_prev()[u] = k == 0 ? 0.0 : torque_prev(k, j);
    s.last_command_step()[u] = k == 0 ? 0u : static_cast<std::uint32_t>(k - 1);
  }
  s.payload_mass(payload(k));
  s.safe_hold_mask(hold);
  s.lost_mask(lost);
  return s;
}

// Joint `joint`'s (1-based) command of step k, its diagnostics derived from `base`.
msg::JointCommand command(int joint, std::uint64_t k, double torque, double base = 10.0,
                          std::uint64_t run = kRun) {
  msg::JointCommand c;
  c.joint(static_cast<std::uint16_t>(joint));
  c.run_id(run);
  c.step(static_cast<std::uint32_t>(k));
  c.torque(torque);
  msg::StepDiagnostics& d = c.diagnostics();
  d.q_hat_next(value(base, k, joint - 1));
  d.model_error(value(base + 10, k, joint - 1));
  d.command_error(value(base + 20, k, joint - 1));
  d.k1(value(base + 30, k, joint - 1));
  d.k2(value(base + 40, k, joint - 1));
  d.k3(value(base + 50, k, joint - 1));
  d.adaptation_active(k % 2 == 1);
  d.model_sensitivity(value(base + 60, k, joint - 1));
  d.guard_events(10 * k + static_cast<std::uint64_t>(joint));
  return c;
}

// The commanded torque of joint j (0-based) at step k: within the limit.
double torque(std::uint64_t k, int j) { return 4.0 * std::sin(value(0.0, k, j)); }

// Every joint's command of step k from its owner (writer kOwner + j).
void take_commands(StepRecorder& r, std::uint64_t k, int joints) {
  for (int j = 0; j < joints; ++j) r.take_command(command(j + 1, k, torque(k, j)), kOwner + j);
}

// States 0..steps and every joint's commands 0..steps − 1.
void take_run(StepRecorder& r, std::uint64_t steps, int joints) {
  for (std::uint64_t k = 0; k <= steps; ++k) {
    r.take_state(state(k));
    if (k < steps) take_commands(r, k, joints);
  }
}

contract::Reference reference(int joints) {
  std::vector<contract::Sinusoid> s;
  for (int j = 0; j < joints; ++j) s.push_back({0.1 * j - 0.5, 0.8, 4.8, 0.25 * j});
  return contract::Reference(s);
}

std::vector<std::string> labels(int joints) {
  std::vector<std::string> l;
  for (int j = 0; j < joints; ++j) l.push_back("label-" + std::to_string(j + 1));
  return l;
}

// A recorder and the record it hands on, kept in memory.
struct Recording {
  explicit Recording(const RecorderSpec& s)
      : sink(s.joints, labels(s.joints), {}), r(s, reference(s.joints), sink) {}
  RecordCollector sink;
  StepRecorder r;
};

// The record: the recorder finished, the scenario's `events` first (as the supervisor's file
// reader orders them).
RunRecord take(Recording& t, int joints, std::vector<EventRow> events = {}) {
  t.r.finish();
  EXPECT_TRUE(t.sink.ended());
  RunRecord rec = t.sink.take(0);
  EXPECT_EQ(rec.joint_count, joints);
  const std::uint64_t end = rec.divergence ? rec.divergence->step : rec.steps_expected;
  rec.events = record_events(std::move(events), std::move(rec.events), end);
  return rec;
}

// Takes the rows and throws them away, allocating nothing.
struct NullSink : RecordSink {
  void on_step(const StepRow& step, const JointRow*, bool complete) override {
    last_step = step.step;
    ++steps;
    if (!complete) ++incomplete;
  }
  void on_event(const EventRow&) override { ++events; }
  void on_end(const RecordEnd& e) override { end = e.end_step; }
  std::uint64_t last_step = 0, steps = 0, incomplete = 0, events = 0, end = 0;
};

TEST(StepRecorder, ACompleteRunGivesTheRowsOfItsSamples) {
  Recording t(spec(3, 2));
  StepRecorder& r = t.r;
  take_run(r, 3, 2);
  EXPECT_EQ(r.advance(), 3u);
  EXPECT_EQ(r.recorded(), 3u);
  EXPECT_TRUE(r.has_final_state());
  EXPECT_EQ(r.first_missing(), "none");
  const contract::Reference ref = reference(2);
  const RunRecord rec = take(t, 2, {{1, kDt, "payload", 2.0, 0}});
  EXPECT_EQ(rec.joint_count, 2);
  EXPECT_EQ(rec.steps_expected, 3u);
  EXPECT_EQ(rec.samples_lost, 0u);
  EXPECT_EQ(rec.controller, labels(2));
  ASSERT_EQ(rec.events.size(), 1u);  // the scenario's, no fault
  EXPECT_EQ(rec.events[0].kind, "payload");
  EXPECT_TRUE(rec.rejected.empty());  // no plant-run statistics
  ASSERT_EQ(rec.steps.size(), 3u);
  ASSERT_EQ(rec.joints.size(), 6u);
  JointVector q_d;
  for (std::uint64_t k = 0; k < 3; ++k) {
    EXPECT_EQ(rec.steps[k].step, k);
    EXPECT_EQ(rec.steps[k].t, static_cast<double>(k) * kDt);
    EXPECT_EQ(rec.steps[k].payload_kg, payload(k));
    ref.position(static_cast<double>(k) * kDt, q_d);
    for (int j = 0; j < 2; ++j) {
      const JointRow& row = rec.at(k, j);
      EXPECT_EQ(row.q, q_true(k, j));
      EXPECT_EQ(row.qdot, qdot_true(k, j));
      EXPECT_EQ(row.q_meas, q_meas(k, j));
      EXPECT_EQ(row.qdot_meas, qdot_meas(k, j));
      EXPECT_EQ(row.q_d, q_d[j]);
      EXPECT_EQ(row.u, torque_prev(k + 1, j));  // the next state's, not the command
      EXPECT_EQ(row.q_hat, value(10, k, j));
      EXPECT_EQ(row.e_m, value(20, k, j));
      EXPECT_EQ(row.e_u, value(30, k, j));
      EXPECT_EQ(row.k1, value(40, k, j));
      EXPECT_EQ(row.k2, value(50, k, j));
      EXPECT_EQ(row.k3, value(60, k, j));
      EXPECT_EQ(row.adapt, k % 2 == 1);
      EXPECT_EQ(row.sens_model, value(70, k, j));
      EXPECT_TRUE(std::isnan(row.sens_true));  // the in-process analysis only
    }
  }
  EXPECT_EQ(rec.guard_events, (std::vector<std::uint64_t>{21, 22}));  // step 2's
}

// issue 21: a Ctrl-C at step 911 of 20 000 reported 19 089 steps lost. A stopped run's record
// ends at the newest state that arrived; only the gaps before it are lost.
TEST(StepRecorder, AStoppedRunEndsAtItsNewestStateWithNothingLostAfter) {
  for (const bool stopped : {true, false}) {
    Recording t(spec(100, 2));
    StepRecorder& r = t.r;
    for (std::uint64_t k = 0; k <= 10; ++k) {
      r.take_state(state(k));
      if (k < 10 && k != 4) take_commands(r, k, 2);
    }
    r.take_command(command(1, 4, torque(4, 0)), kOwner);  // step 4: joint 2's never came
    t.r.finish(stopped);
    const RunRecord rec = t.sink.take(0);
    EXPECT_EQ(rec.steps.size(), stopped ? 10u : 11u) << stopped;
    EXPECT_EQ(rec.samples_lost, stopped ? 1u : 91u) << stopped;  // step 4; and 10..99 if not
  }
}

TEST(StepRecorder, AMissingCommandLeavesItsStepIncompleteAndLost) {
  Recording t(spec(3, 2));
  StepRecorder& r = t.r;
  for (std::uint64_t k = 0; k <= 3; ++k) {
    r.take_state(state(k));
    if (k == 3) break;
    r.take_command(command(1, k, torque(k, 0)), kOwner);
    if (k != 1) r.take_command(command(2, k, torque(k, 1)), kOwner + 1);
  }
  EXPECT_EQ(r.advance(), 1u);  // step 1 waits for joint 2
  EXPECT_TRUE(r.step_complete(0));
  EXPECT_FALSE(r.step_complete(1));
  EXPECT_TRUE(r.step_complete(2));
  EXPECT_EQ(r.first_missing(), "step 1: command of joint 2");
  const RunRecord rec = take(t, 2);
  EXPECT_EQ(rec.samples_lost, 1u);
  ASSERT_EQ(rec.steps.size(), 3u);  // its state is there: the step's row is kept
  const JointRow& row = rec.at(1, 1);
  EXPECT_EQ(row.q, q_true(1, 1));
  EXPECT_EQ(row.u, torque_prev(2, 1));  // what the plant applied, reported by state 2
  EXPECT_TRUE(std::isnan(row.q_hat));   // no diagnostics
  EXPECT_TRUE(std::isnan(row.e_m));
  EXPECT_TRUE(std::isnan(row.k1));
  EXPECT_TRUE(std::isnan(row.sens_model));
  EXPECT_FALSE(row.adapt);
}

TEST(StepRecorder, FirstMissingNamesTheStateTheCommandsAndTheFinalState) {
  Recording t(spec(2, 2));
  StepRecorder& r = t.r;
  EXPECT_EQ(r.first_missing(), "step 0: state, command of joint 1, command of joint 2");
  EXPECT_EQ(r.advance(), 0u);
  r.take_state(state(0));
  take_commands(r, 0, 2);
  take_commands(r, 1, 2);
  EXPECT_EQ(r.first_missing(), "step 1: state");
  r.take_state(state(1));
  EXPECT_EQ(r.first_missing(), "the final state");
  EXPECT_EQ(r.advance(), 2u);  // every step is complete; state 2 only closes the run
  EXPECT_FALSE(r.has_final_state());
  r.take_state(state(2));
  EXPECT_TRUE(r.has_final_state());
  EXPECT_EQ(r.first_missing(), "none");
}

// Joint 2's command of step 2 never comes; the plant holds joint 2 from state `held_from` on.
RunRecord run_with_joint_2_held_from(std::uint64_t held_from, Recording& t) {
  StepRecorder& r = t.r;
  for (std::uint64_t k = 0; k <= 10; ++k) {
    r.take_state(state(k, k >= held_from && k < 9 ? 0b10u : 0u));
    if (k == 10) break;
    r.take_command(command(1, k, torque(k, 0)), kOwner);
    if (k != 2) r.take_command(command(2, k, torque(k, 1)), kOwner + 1);
  }
  r.advance();
  return take(t, 2);
}

TEST(StepRecorder, AJointThePlantHeldIsExcusedFromItsCommands) {
  {
    Recording t(spec(10, 2));
    StepRecorder& r = t.r;
    const RunRecord rec = run_with_joint_2_held_from(7, t);  // 2 + loss_after_steps + 2
    EXPECT_EQ(r.recorded(), 10u);
    EXPECT_EQ(rec.samples_lost, 0u);
  }
  {
    Recording t(spec(10, 2));
    StepRecorder& r = t.r;
    const RunRecord rec = run_with_joint_2_held_from(8, t);  // past the window
    EXPECT_EQ(r.recorded(), 2u);
    EXPECT_EQ(rec.samples_lost, 1u);
  }
  {
    // A state is never excused.
    Recording t(spec(3, 1));
    StepRecorder& r = t.r;
    r.take_state(state(0));
    r.take_command(command(1, 0, 1.0), kOwner);
    r.take_state(state(2, 0b1u));
    r.take_state(state(3, 0b1u));
    EXPECT_EQ(r.advance(), 1u);
    EXPECT_FALSE(r.step_complete(1));
    EXPECT_TRUE(r.step_complete(2));  // no command, but held in state 3
    EXPECT_EQ(take(t, 1).samples_lost, 1u);
  }
}

TEST(StepRecorder, SafeHoldTransitionsBecomeEventsAtTheStepBeforeAfterTheScenarios) {
  Recording t(spec(6, 3));
  StepRecorder& r = t.r;
  constexpr std::uint32_t kJ1 = 0b001u, kJ2 = 0b010u, kJ3 = 0b100u;
  for (std::uint64_t k = 0; k <= 6; ++k) {
    // Joint 1 lost, handed back over, live; joint 2 lost, then live at once; joint 3 handed
    // over (a ramp without a loss), then live.
    const std::uint32_t lost = (k == 2 || k == 3 ? kJ1 : 0u) | (k == 5 ? kJ2 : 0u);
    const std::uint32_t hold = lost | (k == 4 ? kJ1 : 0u) | (k == 1 ? kJ3 : 0u);
    msg::PlantState s = state(k, hold, lost);
    if (k == 2) s.last_command_step()[0] = 0;  // its newest command answered step 0
    r.take_state(s);
    if (k < 6) take_commands(r, k, 3);
  }
  const RunRecord rec =
      take(t, 3, {{1, 1 * kDt, "payload", 1.5, 0}, {4, 4 * kDt, "payload", 0.0, 0}});
  const std::vector<std::tuple<std::uint64_t, double, std::string, double, int>> expected = {
      {0, 0.0, kHandoverEvent, 0, 3},      {1, 1 * kDt, "payload", 1.5, 0},
      {1, 1 * kDt, kJointLostEvent, 0, 1}, {1, 1 * kDt, kJointLiveEvent, 0, 3},
      {3, 3 * kDt, kHandoverEvent, 0, 1},  {4, 4 * kDt, "payload", 0.0, 0},
      {4, 4 * kDt, kJointLiveEvent, 0, 1}, {4, 4 * kDt, kJointLostEvent, 4.0, 2},
      {5, 5 * kDt, kJointLiveEvent, 0, 2}};
  ASSERT_EQ(rec.events.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const EventRow& e = rec.events[i];
    EXPECT_EQ(std::make_tuple(e.step, e.t, e.kind, e.value, e.joint), expected[i]) << "event " << i;
  }
}

TEST(StepRecorder, TheGateRefusesAnotherWritersCommandForAnOwnedJoint) {
  Recording t(spec(3, 2));
  StepRecorder& r = t.r;
  for (std::uint64_t k = 0; k <= 3; ++k) r.take_state(state(k));
  for (std::uint64_t k = 0; k < 3; ++k) {
    r.take_command(command(2, k, torque(k, 1)), kOwner + 1);
  }
  r.take_command(command(1, 0, torque(0, 0)), kOwner);  // kOwner owns joint 1
  r.take_command(command(1, 1, 1.0, 500.0), kIntruder);
  r.take_command(command(1, 2, torque(2, 0)), kOwner);
  EXPECT_EQ(r.advance(), 1u);
  EXPECT_FALSE(r.step_complete(1));
  EXPECT_EQ(r.first_missing(), "step 1: command of joint 1");
  const RunRecord rec = take(t, 2);
  EXPECT_EQ(rec.samples_lost, 1u);
  EXPECT_TRUE(std::isnan(rec.at(1, 0).q_hat));  // the intruder's diagnostics are not recorded
  EXPECT_EQ(rec.at(2, 0).q_hat, q_hat(2, 0));
  EXPECT_EQ(rec.guard_events[0], 21u);  // the owner's of step 2, not the intruder's
}

TEST(StepRecorder, ALostJointPassesToItsNextWriter) {
  Recording t(spec(3, 1));
  StepRecorder& r = t.r;
  r.take_state(state(0));
  r.take_command(command(1, 0, 1.0), kOwner);
  r.take_state(state(1, 0b1u, 0b1u));                    // lost: the gate releases it
  r.take_command(command(1, 1, 1.0, 500.0), kIntruder);  // the restarted controller
  r.take_command(command(1, 2, 1.0), kOwner);            // the old one is foreign now
  r.take_state(state(2, 0b1u));
  r.take_state(state(3, 0b1u));
  EXPECT_EQ(r.advance(), 3u);  // step 2 is excused: held
  const RunRecord rec = take(t, 1);
  EXPECT_EQ(rec.at(1, 0).q_hat, value(500.0, 1, 0));
  EXPECT_TRUE(std::isnan(rec.at(2, 0).q_hat));
}

TEST(StepRecorder, TheGateRefusesWhatThePlantWould) {
  Recording t(spec(2, 2));
  StepRecorder& r = t.r;
  r.take_state(state(0));
  r.take_state(state(1));
  r.take_state(state(2));
  r.take_command(command(1, 0, std::numeric_limits<double>::quiet_NaN()), kOwner);
  r.take_command(command(1, 0, kLimit + 0.5), kOwner);
  r.take_command(command(1, 0, 1.0, 10.0, kRun + 1), kOwner);  // another run's
  r.take_command(command(0, 0, 1.0), kOwner);                  // no such joints
  r.take_command(command(3, 0, 1.0), kOwner);
  r.take_command(command(1, 2, 1.0), kOwner);  // step N: there is no step N
  EXPECT_EQ(r.first_missing(), "step 0: command of joint 1, command of joint 2");
  r.take_command(command(1, 1, 1.0), kOwner);
  r.take_command(command(1, 0, 1.0), kOwner);  // older than the joint's newest: stale
  r.take_command(command(2, 0, -kLimit), kOwner + 1);
  r.take_command(command(2, 1, kLimit), kOwner + 1);
  EXPECT_EQ(r.first_missing(), "step 0: command of joint 1");
  EXPECT_EQ(r.advance(), 0u);
  EXPECT_TRUE(r.step_complete(1));
}

TEST(StepRecorder, IgnoresAnotherRunsSamples) {
  Recording t(spec(1, 1));
  StepRecorder& r = t.r;
  r.take_state(state(0, 0, 0, kRun + 1));
  r.take_state(state(1, 0, 0, kRun + 1));
  r.take_command(command(1, 0, 1.0, 10.0, kRun + 1), kOwner);
  msg::LoopStatistics st;
  st.participant("plant-run");
  st.run_id(kRun + 1);
  r.take_statistics(st);
  st.participant("plant");  // this run's, but a window's, not the whole run's
  st.run_id(kRun);
  r.take_statistics(st);
  EXPECT_FALSE(r.run_statistics());
  EXPECT_FALSE(r.has_final_state());
  EXPECT_EQ(r.first_missing(), "step 0: state, command of joint 1");
  // The other run's command did not make its writer joint 1's owner.
  r.take_command(command(1, 0, 1.0), kIntruder);
  r.take_state(state(0));
  EXPECT_EQ(r.advance(), 1u);
  const RunRecord rec = take(t, 1);
  EXPECT_EQ(rec.steps.size(), 1u);
  EXPECT_EQ(rec.at(0, 0).q, q_true(0, 0));
}

TEST(StepRecorder, IgnoresAStateBeyondTheLastStep) {
  Recording t(spec(2, 1));
  StepRecorder& r = t.r;
  take_run(r, 1, 1);  // states 0, 1 and command 0
  r.take_command(command(1, 1, 2.0), kOwner);
  r.take_state(state(3, 0b1u, 0b1u));
  EXPECT_FALSE(r.has_final_state());
  EXPECT_EQ(r.first_missing(), "the final state");
  const RunRecord rec = take(t, 1);
  EXPECT_TRUE(rec.events.empty());  // its masks are not read
  EXPECT_EQ(rec.at(1, 0).u, 2.0);   // no state 2: the commanded torque, not state 3's
  EXPECT_EQ(rec.at(0, 0).u, torque_prev(1, 0));
}

TEST(StepRecorder, StepsWithoutAStateAreLeftOutOfTheRows) {
  Recording t(spec(4, 2));
  StepRecorder& r = t.r;
  for (std::uint64_t k = 0; k <= 4; ++k) {
    if (k != 2) r.take_state(state(k));
    if (k < 4) take_commands(r, k, 2);
  }
  EXPECT_EQ(r.advance(), 2u);
  EXPECT_EQ(r.first_missing(), "step 2: state");
  const RunRecord rec = take(t, 2);
  EXPECT_EQ(rec.samples_lost, 1u);
  ASSERT_EQ(rec.steps.size(), 3u);
  ASSERT_EQ(rec.joints.size(), 6u);
  EXPECT_EQ(rec.steps[2].step, 3u);
  EXPECT_EQ(rec.steps[2].t, 3 * kDt);
  EXPECT_EQ(rec.steps[2].payload_kg, payload(3));
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(rec.at(1, j).q, q_true(1, j));
    EXPECT_EQ(rec.at(1, j).u, torque(1, j));  // no state 2: the command
    EXPECT_EQ(rec.at(2, j).q, q_true(3, j));  // step 3's row follows step 1's
    EXPECT_EQ(rec.at(2, j).q_hat, q_hat(3, j));
    EXPECT_EQ(rec.at(2, j).u, torque_prev(4, j));
  }
}

TEST(StepRecorder, WithoutTheFinalStateTheLastStepHasTheLimitedCommand) {
  Recording t(spec(2, 3));
  StepRecorder& r = t.r;
  take_run(r, 1, 3);  // states 0, 1 and the commands of step 0
  r.take_command(command(1, 1, 4.5), kOwner);
  r.take_command(command(2, 1, -kLimit), kOwner + 1);  // at the limit: the plant applies it
  EXPECT_EQ(r.advance(), 1u);
  EXPECT_FALSE(r.has_final_state());
  EXPECT_EQ(r.first_missing(), "step 1: command of joint 3");
  const RunRecord rec = take(t, 3);
  EXPECT_EQ(rec.samples_lost, 1u);
  ASSERT_EQ(rec.steps.size(), 2u);
  EXPECT_EQ(rec.at(1, 0).u, 4.5);
  EXPECT_EQ(rec.at(1, 1).u, -kLimit);
  EXPECT_TRUE(std::isnan(rec.at(1, 2).u));  // neither a state nor a command: no torque
  EXPECT_EQ(rec.at(0, 2).u, torque_prev(1, 2));
}

TEST(StepRecorder, TheRejectedCountsComeFromThePlantRunStatistics) {
  Recording t(spec(1, 1));
  StepRecorder& r = t.r;
  take_run(r, 1, 1);
  msg::LoopStatistics st;
  st.participant("plant-run");
  st.run_id(kRun);
  st.rejected_wrong_run(100);
  r.take_statistics(st);  // replaced by the newer one
  st.rejected_wrong_run(1);
  st.rejected_joint(2);
  st.rejected_non_finite(3);
  st.rejected_over_limit(4);
  st.rejected_stale(5);
  st.rejected_future(6);
  st.rejected_foreign_writer(7);
  st.latency_p50_us(250.0);
  r.take_statistics(st);
  ASSERT_TRUE(r.run_statistics());
  EXPECT_EQ(r.run_statistics()->latency_p50_us(), 250.0);
  const RunRecord rec = take(t, 1);
  const std::vector<std::pair<std::string, std::uint64_t>> expected = {
      {"wrong_run", 1}, {"joint", 2},  {"non_finite", 3},    {"over_limit", 4},
      {"stale", 5},     {"future", 6}, {"foreign_writer", 7}};
  EXPECT_EQ(rec.rejected, expected);
  EXPECT_TRUE(r.run_statistics());  // still there for the run's timing
}

TEST(StepRecorder, GuardEventsKeepTheNewestStepsCount) {
  Recording t(spec(3, 2));
  StepRecorder& r = t.r;
  auto c = command(1, 0, 1.0);
  for (std::uint64_t k = 0; k < 3; ++k) {
    c = command(1, k, 1.0);
    c.diagnostics().guard_events(k == 1 ? 5 : 2 * k);
    r.take_command(c, kOwner);
  }
  c = command(1, 2, 1.0);
  c.diagnostics().guard_events(100);
  r.take_command(c, kIntruder);  // refused
  c.diagnostics().guard_events(6);
  r.take_command(c, kOwner);  // step 2 again, from the owner: the newest
  const RunRecord rec = take(t, 2);
  EXPECT_EQ(rec.guard_events, (std::vector<std::uint64_t>{6, 0}));  // joint 2 sent nothing
}

TEST(StepRecorder, TakingSamplesDoesNotAllocate) {
  constexpr std::uint64_t kSteps = 50;
  std::vector<msg::PlantState> states;
  std::vector<msg::JointCommand> commands;
  for (std::uint64_t k = 0; k <= kSteps; ++k) {
    states.push_back(state(k, k > 20 && k < 30 ? 0b100u : 0u, k > 20 && k < 25 ? 0b100u : 0u));
    for (int j = 0; j < 3 && k < kSteps; ++j) commands.push_back(command(j + 1, k, torque(k, j)));
  }
  msg::LoopStatistics st;
  st.participant("plant-run");
  st.run_id(kRun);
  // A window smaller than the run: its slots are reused.
  RecorderSpec sp = spec(kSteps, 3);
  sp.window = 12;
  NullSink sink;
  StepRecorder r(sp, reference(3), sink);
  const std::uint64_t before = armloop::testing::allocations();
  for (std::uint64_t k = 0; k <= kSteps; ++k) {
    r.take_state(states[k]);
    for (int j = 0; j < 3 && k < kSteps; ++j) {
      r.take_command(commands[3 * k + static_cast<std::size_t>(j)], kOwner + j);
    }
    r.take_statistics(st);
    r.advance();
  }
  const bool complete = r.step_complete(kSteps - 1) && r.has_final_state();
  const std::uint64_t allocations = armloop::testing::allocations() - before;
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(complete);
  EXPECT_EQ(r.recorded(), kSteps);
  EXPECT_EQ(r.handed_on(), kSteps + 1);  // every step, and state N's events
  EXPECT_EQ(sink.steps, kSteps);
  EXPECT_EQ(sink.events, 3u);  // joint 3 lost at step 20, handed over at 24, live at 29
}

// What the supervisor streams: a step goes to the sink once it is complete and the next state
// reported its torque, in step order, not at the end.
TEST(StepRecorder, HandsEachStepOnOnceTheNextStateIsIn) {
  NullSink sink;
  StepRecorder r(spec(100, 2), reference(2), sink);
  for (std::uint64_t k = 0; k < 10; ++k) {
    r.take_state(state(k));
    take_commands(r, k, 2);
  }
  EXPECT_EQ(r.advance(), 10u);
  EXPECT_EQ(r.handed_on(), 9u);  // step 9 waits for state 10's torque
  EXPECT_EQ(sink.steps, 9u);
  EXPECT_EQ(sink.last_step, 8u);
  r.take_state(state(10));
  r.advance();
  EXPECT_EQ(sink.steps, 10u);
  EXPECT_EQ(sink.end, 0u);  // not ended
}

// The window bounds what is in flight: its memory does not depend on the run's length. The rows
// of a run far longer than the window are those of an unbounded one.
TEST(StepRecorder, AWindowShorterThanTheRunGivesTheSameRecord) {
  constexpr std::uint64_t kSteps = 300;
  RecorderSpec large = spec(kSteps, 2);
  large.divergence = {1e9, 1e9};  // the test's states grow with k
  RecorderSpec small = large;
  small.window = 8;
  Recording a(small), b(large);
  for (Recording* t : {&a, &b}) {
    for (std::uint64_t k = 0; k <= kSteps; ++k) {
      t->r.take_state(state(k, k >= 100 && k < 110 ? 0b10u : 0u, k >= 100 && k < 105 ? 0b10u : 0u));
      if (k >= kSteps) continue;
      if (k != 200) t->r.take_command(command(1, k, torque(k, 0)), kOwner);
      if (k < 99 || k >= 110) t->r.take_command(command(2, k, torque(k, 1)), kOwner + 1);
      t->r.advance();
    }
  }
  const RunRecord ra = take(a, 2), rb = take(b, 2);
  ASSERT_EQ(ra.steps.size(), rb.steps.size());
  ASSERT_EQ(ra.steps.size(), kSteps);
  for (std::size_t i = 0; i < ra.joints.size(); ++i) {
    const JointRow &x = ra.joints[i], &y = rb.joints[i];
    EXPECT_EQ(std::tie(x.q, x.u, x.q_d), std::tie(y.q, y.u, y.q_d)) << "row " << i;
    EXPECT_EQ(std::isnan(x.q_hat), std::isnan(y.q_hat)) << "row " << i;
  }
  EXPECT_EQ(ra.samples_lost, rb.samples_lost);
  // Step 200; and 109, joint 2's last missing command, which no later state excuses (the
  // plant's hold ends at state 110).
  EXPECT_EQ(ra.samples_lost, 2u);
  ASSERT_EQ(ra.events.size(), 3u);
  EXPECT_EQ(ra.events[0].kind, kJointLostEvent);
  EXPECT_EQ(ra.events[0].step, 99u);
}

// A step that stays incomplete is handed on as it is when a sample a window later comes; later
// samples for it are ignored.
TEST(StepRecorder, AnIncompleteStepIsGivenUpWhenTheWindowMovesOn) {
  RecorderSpec sp = spec(40, 2);
  sp.window = 8;
  Recording t(sp);
  StepRecorder& r = t.r;
  for (std::uint64_t k = 0; k <= 12; ++k) {
    r.take_state(state(k));
    r.take_command(command(1, k, torque(k, 0)), kOwner);
    if (k != 3) r.take_command(command(2, k, torque(k, 1)), kOwner + 1);
    r.advance();
  }
  EXPECT_EQ(r.recorded(), 3u);
  EXPECT_EQ(r.handed_on(), 12u);  // step 3 given up when step 11 came, then 4..11 complete
  EXPECT_EQ(r.first_missing(), "step 3: command of joint 2");
  r.take_command(command(2, 3, torque(3, 1)), kOwner + 1);  // too late: ignored
  EXPECT_FALSE(r.step_complete(3));
  for (std::uint64_t k = 13; k <= 40; ++k) {
    r.take_state(state(k));
    if (k < 40) take_commands(r, k, 2);
  }
  const RunRecord rec = take(t, 2);
  EXPECT_EQ(rec.samples_lost, 1u);
  ASSERT_EQ(rec.steps.size(), 40u);
  EXPECT_TRUE(std::isnan(rec.at(3, 1).q_hat));
  EXPECT_EQ(rec.at(3, 1).u, torque_prev(4, 1));
  EXPECT_EQ(rec.at(4, 1).q_hat, q_hat(4, 1));
}

TEST(StepRecorder, TheRecordIsTakenOnce) {
  Recording t(spec(2, 1));
  StepRecorder& r = t.r;
  take_run(r, 2, 1);
  EXPECT_EQ(r.advance(), 2u);
  EXPECT_EQ(take(t, 1).steps.size(), 2u);
  r.take_state(state(0));  // ignored: the samples are gone
  r.take_command(command(1, 0, 1.0), kOwner);
  EXPECT_EQ(r.recorded(), 2u);  // what the node still reports
  EXPECT_TRUE(r.has_final_state());
  EXPECT_FALSE(r.step_complete(0));
  EXPECT_EQ(r.first_missing(), "");
  EXPECT_THROW(take(t, 1), std::logic_error);
}

TEST(StepRecorder, RefusesAJointCountItCannotCarryAndAShortReference) {
  NullSink sink;
  EXPECT_THROW(StepRecorder(spec(1, 0), reference(1), sink), ConfigError);
  EXPECT_THROW(StepRecorder(spec(1, kMaxJoints + 1), reference(kMaxJoints + 1), sink), ConfigError);
  EXPECT_NO_THROW(StepRecorder(spec(1, kMaxJoints), reference(kMaxJoints), sink));
  EXPECT_THROW(StepRecorder(spec(1, 2), reference(1), sink), ConfigError);
}

}  // namespace
}  // namespace armloop::supervisor
