// The basics every process resolves alike: the arm, the length, the reference, the fault script,
// the nominal inertias and how many readers of the arm's state the run has. They never depend on
// the controllers' section, which only the controllers (and the supervisor) resolve.
#include "run_contract/run_basics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  EXPECT_DOUBLE_EQ(b.applied_torque(1e9), 1e9);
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
  EXPECT_DOUBLE_EQ(b.applied_torque(80.0), 50.0);
  EXPECT_DOUBLE_EQ(b.applied_torque(-80.0), -50.0);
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
  EXPECT_THAT(error_of("duration_s: 1\n"), HasSubstr("t.textproto: name: required"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 0.0001\n"),
              HasSubstr("t.textproto:2: duration_s: shorter than one step"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\narm { dt: 0.5 }\n"),
              HasSubstr(":3: arm.dt: must be in (0, 0.1]"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n script { t_s: 0.1 joint: 3 "
                       "kill_controller {} }\n}\n"),
              HasSubstr(":4: faults.script[0].joint: must be 1..2"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n script { t_s: 0.1 joint: 1 "
                       "delay_commands { duration_s: 0.1 delay_s: 1 } }\n}\n"),
              HasSubstr("delay_commands.delay_s: must be 1..256 steps"));
}

}  // namespace
}  // namespace armloop::contract
