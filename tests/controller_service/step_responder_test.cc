// StepResponder: a joint's command for the plant's state k computes every number as the in-process
// runner does (supervisor/inprocess_runner.cc: the reference, joint_input, the controller's step,
// the torque limit), bit for bit, with the step's diagnostics; it answers only this run's and
// joint's states not answered yet, and allocates nothing per step.
#include "controller_service/step_responder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "controller_service/controller_config.h"
#include "controller_service/controller_setup.h"
#include "controller_service/joint_inputs.h"
#include "run_contract/run_basics.h"
#include "run_contract/scenario_file.h"
#include "tests/common/allocation_counter.h"

namespace armloop::controller {
namespace {

constexpr std::uint64_t kRun = 0x5eed, kProcess = 0xc0ffee;

std::string scenario(const std::string& controller, double torque_limit = 400.0) {
  return "name: \"t\"\nduration_s: 2\nreference { paper_eq23 {} }\nseed: 3\ntorque_limit: " +
         std::to_string(torque_limit) + "\ncontroller { joint: 0 " + controller + " }\n";
}

// A run's basics and joint `joint`'s (1-based) controller resolved from a scenario, as the node
// resolves them; twin() builds another one just like it.
struct Joint {
  Joint(const std::string& text, int joint)
      : source(contract::ScenarioSource::parse(text, "t.textproto")),
        basics(contract::resolve_basics(source)),
        spec(resolve_controller(source, basics, joint - 1)),
        index(joint - 1),
        controller(twin()) {}
  std::unique_ptr<JointController> twin() const { return build_controller(basics, spec, index); }

  contract::ScenarioSource source;
  contract::RunBasics basics;
  ControllerSpec spec;
  int index;
  std::unique_ptr<JointController> controller;
};

// The arm's measured state at step k: near the reference, never on it, each joint its own.
double measured_q(std::uint64_t k, int j) {
  const double t = 0.002 * static_cast<double>(k);
  return 0.1 * (j + 1) * std::sin(3.0 * t) + 0.02 * std::cos(17.0 * t + j);
}
double measured_qdot(std::uint64_t k, int j) {
  return 0.3 * (j + 1) * std::cos(3.0 * 0.002 * static_cast<double>(k));
}

msg::JointState state(std::uint64_t k, int joint, std::uint64_t run = kRun) {
  msg::JointState s;
  s.joint(static_cast<std::uint16_t>(joint));
  s.run_id(run);
  s.step(static_cast<std::uint32_t>(k));
  s.q(measured_q(k, joint - 1));
  s.qdot(measured_qdot(k, joint - 1));
  return s;
}

msg::PlantState plant_state(std::uint64_t k, int n, std::uint64_t run = kRun) {
  msg::PlantState s;
  s.run_id(run);
  s.step(static_cast<std::uint32_t>(k));
  s.joint_count(static_cast<std::uint16_t>(n));
  for (int j = 0; j < n; ++j) {
    s.q()[static_cast<std::size_t>(j)] = measured_q(k, j);
    s.qdot()[static_cast<std::size_t>(j)] = measured_qdot(k, j);
  }
  return s;
}

// Step k as supervisor/inprocess_runner.cc computes it, with the whole arm measured.
JointOutput inprocess_step(const contract::RunBasics& run, JointController& c, int joint0,
                           std::uint64_t k, ArmSignals& arm, JointVector& q_d_next) {
  arm.q.resize(run.joint_count());
  arm.qdot.resize(run.joint_count());
  for (int j = 0; j < run.joint_count(); ++j) {
    arm.q[j] = measured_q(k, j);
    arm.qdot[j] = measured_qdot(k, j);
  }
  sample_reference(run, k, arm, q_d_next);
  return c.step(joint_input(k, joint0, arm, q_d_next));
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }  // NaN too

void expect_command_is(const msg::JointCommand& c, const contract::RunBasics& run,
                       const JointOutput& out, const JointController& twin, std::uint64_t k) {
  EXPECT_TRUE(same_bits(c.torque(), run.applied_torque(c.joint() - 1, out.u))) << k;
  const msg::StepDiagnostics& d = c.diagnostics();
  EXPECT_TRUE(same_bits(d.q_hat_next(), out.q_hat_next)) << k;
  EXPECT_TRUE(same_bits(d.model_error(), out.model_error)) << k;
  EXPECT_TRUE(same_bits(d.command_error(), out.command_error)) << k;
  EXPECT_TRUE(same_bits(d.k1(), out.k1)) << k;
  EXPECT_TRUE(same_bits(d.k2(), out.k2)) << k;
  EXPECT_TRUE(same_bits(d.k3(), out.k3)) << k;
  EXPECT_TRUE(same_bits(d.model_sensitivity(), out.model_sensitivity)) << k;
  EXPECT_EQ(d.adaptation_active(), out.adaptation_active) << k;
  EXPECT_EQ(d.guard_events(), twin.guard_events()) << k;
}

TEST(StepResponderTest, AnswersBitForBitAsTheInProcessRunnerSteps) {
  for (const char* controller :
       {"neuro_pid { variant: \"paper\" }", "neuro_pid { variant: \"normalized\" }",
        "fixed_pid { gains { omega_rad_s: 10 } }"}) {
    for (int joint : {1, 2}) {
      Joint j(scenario(controller), joint);
      const std::unique_ptr<JointController> twin = j.twin();
      StepResponder responder(j.basics, joint, kRun, kProcess, *j.controller);
      ArmSignals arm;
      JointVector q_d_next;
      for (std::uint64_t k = 0; k < 1000; ++k) {
        const JointOutput out = inprocess_step(j.basics, *twin, joint - 1, k, arm, q_d_next);
        expect_command_is(responder.answer(state(k, joint)), j.basics, out, *twin, k);
        if (::testing::Test::HasFailure()) FAIL() << controller << ", joint " << joint;
      }
    }
  }
}

TEST(StepResponderTest, TheTorqueIsLimitedAsThePlantAppliesIt) {
  Joint j(scenario("fixed_pid { gains { omega_rad_s: 10 } }", 0.5), 1);
  StepResponder responder(j.basics, 1, kRun, kProcess, *j.controller);
  const std::unique_ptr<JointController> twin = j.twin();
  ArmSignals arm;
  JointVector q_d_next;
  int limited = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const JointOutput out = inprocess_step(j.basics, *twin, 0, k, arm, q_d_next);
    const double torque = responder.answer(state(k, 1)).torque();
    EXPECT_LE(std::abs(torque), 0.5) << k;
    if (std::abs(out.u) > 0.5) {
      EXPECT_EQ(torque, std::copysign(0.5, out.u)) << k;
      ++limited;
    }
  }
  EXPECT_GT(limited, 0);  // the PID asked for more than 0.5 N·m
}

TEST(StepResponderTest, TheCommandNamesItsJointRunStepAndProcess) {
  Joint j(scenario("fixed_pid {}"), 2);
  StepResponder responder(j.basics, 2, kRun, kProcess, *j.controller);
  const msg::JointCommand& c = responder.answer(state(0, 2));
  EXPECT_EQ(c.joint(), 2);
  EXPECT_EQ(c.run_id(), kRun);
  EXPECT_EQ(c.step(), 0u);
  EXPECT_EQ(c.controller_run_id(), kProcess);
  EXPECT_EQ(&responder.answer(state(1, 2)), &c);  // one command, filled again
  EXPECT_EQ(c.step(), 1u);
}

TEST(StepResponderTest, WantsOnlyThisRunsAndJointsStatesNotAnsweredYet) {
  Joint j(scenario("fixed_pid {}"), 2);
  StepResponder responder(j.basics, 2, kRun, kProcess, *j.controller);
  EXPECT_EQ(responder.steps(), 0u);
  EXPECT_TRUE(responder.wants(state(0, 2)));
  EXPECT_FALSE(responder.wants(state(0, 1)));            // another joint's
  EXPECT_FALSE(responder.wants(state(0, 2, kRun + 1)));  // another run's
  responder.answer(state(0, 2));
  EXPECT_EQ(responder.steps(), 1u);
  EXPECT_FALSE(responder.wants(state(0, 2)));  // sent again to a rejoining controller
  EXPECT_TRUE(responder.wants(state(1, 2)));
  EXPECT_TRUE(responder.wants(state(7, 2)));  // a gap is answered (free-run: the newest state)
  responder.resume_at(500);                   // resumed from the checkpoint of step 500
  EXPECT_EQ(responder.steps(), 500u);
  EXPECT_FALSE(responder.wants(state(499, 2)));
  EXPECT_TRUE(responder.wants(state(500, 2)));
  responder.answer(state(500, 2));
  EXPECT_EQ(responder.steps(), 501u);
}

TEST(StepResponderTest, AResumedControllerStartsFromThePlantsTorqueNotTheCheckpoints) {
  for (const char* kind : {"fixed_pid {}", "neuro_pid { variant: \"normalized\" }",
                           "neuro_pid { variant: \"paper\" }"}) {
    Joint j(scenario(kind), 1);
    StepResponder responder(j.basics, 1, kRun, kProcess, *j.controller);
    for (std::uint64_t k = 0; k < 200; ++k) responder.answer(state(k, 1));
    responder.resume_at(200);  // the checkpoint of step 200; the plant is at step 900
    msg::JointState now = state(900, 1);
    now.q(now.q() + 0.4);        // the arm fell while the joint was lost
    now.torque_applied(-35.25);  // the fallback's torque
    EXPECT_NEAR(responder.answer(now).torque(), -35.25, 1e-6) << kind;
    // Then its own law again, from there: the next answer moves on the error it sees.
    EXPECT_NE(responder.answer(state(901, 1)).torque(), -35.25) << kind;
  }
}

TEST(StepResponderTest, ACentralizedControllerTakesTheWholeArmFromThePlantStateOfItsStep) {
  Joint j(scenario("computed_torque { omega_rad_s: 15 }"), 2);
  ASSERT_TRUE(j.spec.centralized());
  const int n = j.basics.joint_count();
  const std::unique_ptr<JointController> twin = j.twin();
  StepResponder responder(j.basics, 2, kRun, kProcess, *j.controller);
  ArmSignals arm;
  JointVector q_d_next;
  for (std::uint64_t k = 0; k < 300; ++k) {
    EXPECT_FALSE(responder.take_arm(plant_state(k + 1, n), k));        // another step's
    EXPECT_FALSE(responder.take_arm(plant_state(k, n, kRun + 1), k));  // another run's
    ASSERT_TRUE(responder.take_arm(plant_state(k, n), k));
    const JointOutput out = inprocess_step(j.basics, *twin, 1, k, arm, q_d_next);
    expect_command_is(responder.answer(state(k, 2)), j.basics, out, *twin, k);
  }
}

TEST(StepResponderTest, AnsweringAllocatesNothing) {
  for (const char* controller : {"neuro_pid { variant: \"paper\" }", "computed_torque {}"}) {
    Joint j(scenario(controller), 1);
    StepResponder responder(j.basics, 1, kRun, kProcess, *j.controller);
    msg::JointState s = state(0, 1);
    const msg::PlantState arm = plant_state(0, j.basics.joint_count());
    const std::uint64_t before = testing::allocations();
    double sum = 0.0;
    for (std::uint64_t k = 0; k < 500; ++k) {
      s.step(static_cast<std::uint32_t>(k));
      responder.take_arm(arm, 0);
      sum += responder.answer(s).torque();
    }
    EXPECT_EQ(testing::allocations(), before) << controller;
    EXPECT_TRUE(std::isfinite(sum)) << controller;
  }
}

}  // namespace
}  // namespace armloop::controller
