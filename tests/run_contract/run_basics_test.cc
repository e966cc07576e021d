// The basics every process resolves alike: the arm, the length, the reference, the fault script,
// the nominal inertias and how many readers of the arm's state the run has. They never depend on
// the controllers' section, which only the controllers (and the supervisor) resolve.
#include "run_contract/run_basics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::contract {
namespace {

using ::testing::HasSubstr;

RunBasics basics(const std::string& text) {
  return resolve_basics(ScenarioSource::parse(text, "t.textproto"));
}

std::string error_of(const std::string& text) {
  try {
    basics(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunBasicsTest, ThePapersArmAndTrajectoryByDefault) {
  const RunBasics b = basics("name: \"t\"\nduration_s: 1\n");
  EXPECT_EQ(b.joint_count(), 2);
  EXPECT_EQ(b.steps, 500u);
  EXPECT_DOUBLE_EQ(b.dt(), 0.002);
  EXPECT_DOUBLE_EQ(b.nominal_inertia[0], 10.0);
  EXPECT_DOUBLE_EQ(b.nominal_inertia[1], 2.0);
  EXPECT_EQ(b.plant_state_readers, 1);  // the recorder only
  EXPECT_FALSE(b.torque_limit);
  EXPECT_EQ(b.checkpoint_period_steps, 250u);
  EXPECT_DOUBLE_EQ(b.applied_torque(0, 1e9), 1e9);
}

TEST(RunBasicsTest, OtherArmsDesignOnTheMassMatrixDiagonalAtTheStartPose) {
  const RunBasics b = basics(R"(name: "t"
duration_s: 1
arm { links { length_m: 0.4 mass_kg: 3 } links { length_m: 0.3 mass_kg: 2 }
      links { length_m: 0.2 mass_kg: 1 } }
reference { sinusoids { joint { offset_rad: 0.1 period_s: 2 } joint { offset_rad: 0.2 period_s: 2 }
                        joint { offset_rad: -0.3 period_s: 2 } } }
torque_limit: 50
)");
  ASSERT_EQ(b.joint_count(), 3);
  JointVector q_d0;
  b.reference.position(0.0, q_d0);
  const JointMatrix m = plant::ArmDynamics(b.arm).mass_matrix(q_d0, 0.0);
  for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(b.nominal_inertia[j], m(j, j));
  for (int j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(b.applied_torque(j, 80.0), 50.0);
    EXPECT_DOUBLE_EQ(b.applied_torque(j, -80.0), -50.0);
  }
}

TEST(RunBasicsTest, PerJointTorqueLimitsReplaceTheCommonOne) {
  const RunBasics b = basics(R"(name: "t"
duration_s: 1
torque_limit: 50
torque_limits_nm: [300, 20]
)");
  EXPECT_EQ(b.torque_limit_of(0), 300.0);
  EXPECT_EQ(b.torque_limit_of(1), 20.0);
  EXPECT_DOUBLE_EQ(b.applied_torque(0, 80.0), 80.0);
  EXPECT_DOUBLE_EQ(b.applied_torque(1, -80.0), -20.0);
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ntorque_limits_nm: [300]\n"),
              ::testing::HasSubstr(":3: torque_limits_nm: one per joint (2), got 1"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ntorque_limits_nm: [300, -1]\n"),
              ::testing::HasSubstr("torque_limits_nm"));
}

TEST(RunBasicsTest, CountsTheCentralizedControllersAsReadersOfTheArmsState) {
  EXPECT_EQ(basics("name: \"t\"\nduration_s: 1\ncontroller { joint: 0 computed_torque {} }\n")
                .plant_state_readers,
            3);
  EXPECT_EQ(basics("name: \"t\"\nduration_s: 1\ncontroller { joint: 0 fixed_pid {} }\n"
                   "controller { joint: 2 computed_torque {} }\n")
                .plant_state_readers,
            2);
}

TEST(RunBasicsTest, DoesNotReadTheControllersSection) {
  // A controller section only the controllers can judge: the basics resolve all the same.
  EXPECT_NO_THROW(basics("name: \"t\"\nduration_s: 1\ncontroller { joint: 7 }\n"));
}

TEST(RunBasicsTest, TheFaultScriptInStepOrder) {
  const RunBasics b = basics(R"(name: "t"
duration_s: 2
faults {
  checkpoint_period_s: 0.1
  script { t_s: 1.5 joint: 2 drop_commands { duration_s: 0.1 } }
  script { t_s: 0.5 joint: 1 kill_controller { restart_after_s: 0.3 } }
  script { t_s: 1.0 joint: 1 delay_commands { duration_s: 0.2 delay_s: 0.01 } }
}
)");
  ASSERT_EQ(b.fault_script.size(), 3u);
  EXPECT_EQ(b.checkpoint_period_steps, 50u);
  EXPECT_STREQ(b.fault_script[0].name(), "kill_controller");
  EXPECT_EQ(b.fault_script[0].step, 250u);
  EXPECT_DOUBLE_EQ(*b.fault_script[0].restart_after_s, 0.3);
  EXPECT_STREQ(b.fault_script[1].name(), "delay_commands");
  EXPECT_EQ(b.fault_script[1].window_steps, 100u);
  EXPECT_EQ(b.fault_script[1].delay_steps, 5u);
  EXPECT_EQ(b.fault_script[2].joint, 2);
}

TEST(RunBasicsTest, RejectsBadValuesWithTheLineOfTheField) {
  // A field the file leaves out: at the line of the enclosing message, line 1 at the top level.
  EXPECT_THAT(error_of("duration_s: 1\n"), HasSubstr("t.textproto:1: name: required"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 0.0001\n"),
              HasSubstr("t.textproto:2: duration_s: shorter than one step"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\narm { dt: 0.5 }\n"),
              HasSubstr(":3: arm.dt: must be in [1e-05, 0.1]"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n script { t_s: 0.1 joint: 3 "
                       "kill_controller {} }\n}\n"),
              HasSubstr(":4: faults.script[0].joint: must be 1..2"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n script { t_s: 0.1 joint: 1 "
                       "delay_commands { duration_s: 0.1 delay_s: 1 } }\n}\n"),
              HasSubstr("delay_commands.delay_s: must be 1..256 steps"));
}

// dt within [10 µs, 100 ms] (run_params.h): below it, 1e-300 once overflowed the step count
// (std::length_error) and 1e-9 exhausted memory (std::bad_alloc).
TEST(RunBasicsTest, RefusesAStepOutsideItsPhysicalRange) {
  for (const char* dt : {"1e-300", "1e-9", "1e-6", "0.2"}) {
    EXPECT_THAT(error_of(std::string("name: \"t\"\nduration_s: 1\narm {\n  dt: ") + dt + "\n}\n"),
                HasSubstr("t.textproto:4: arm.dt: must be in [1e-05, 0.1] s, got"))
        << dt;
  }
  EXPECT_EQ(basics("name: \"t\"\nduration_s: 0.01\narm { dt: 1e-5 }\n").steps, 1000u);
}

// steps × joints at most kMaxRecordJointSteps: 4 000 000 = 2 000 000 steps of the two-link arm.
TEST(RunBasicsTest, RefusesARunLongerThanTheRecordHolds) {
  // 3600 s at 500 Hz: 1 800 000 steps × 2 joints = 3 600 000 joint-steps, within.
  EXPECT_EQ(basics("name: \"t\"\nduration_s: 3600\n").steps, 1800000u);
  // 30 s at 100 kHz: 3 000 000 steps × 2 = 6 000 000, beyond; named at duration_s's line.
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 30\narm { dt: 1e-5 }\n"),
              HasSubstr("t.textproto:2: duration_s: 30 s at dt = 1e-05 s is 3000000 steps × 2 "
                        "joints = 6000000 joint-steps, more than the 4000000 a record holds"));
}

// round(seconds / dt) never overflows: a huge or NaN time saturates instead of being undefined.
TEST(RunBasicsTest, StepsOfSaturates) {
  const RunBasics b = basics("name: \"t\"\nduration_s: 1\n");
  EXPECT_EQ(b.steps_of(1e300), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(b.steps_of(-1.0), 0u);
  EXPECT_EQ(b.steps_of(std::nan("")), 0u);
  EXPECT_EQ(b.steps_of(0.5), 250u);
}

}  // namespace
}  // namespace armloop::contract
