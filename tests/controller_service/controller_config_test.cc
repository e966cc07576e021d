// A joint's part of a run: each controller resolves its own joint's entry (or the joint-0 one).
#include "controller_service/controller_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"

namespace armloop::controller {
namespace {

using ::testing::HasSubstr;

constexpr const char* kTwoEntries = R"(name: "t"
duration_s: 1
seed: 7
controller { joint: 0 fixed_pid { gains { omega_rad_s: 10 } } }
controller { joint: 2 neuro_pid { variant: "normalized" load_weights: "w/j{joint}.textproto"
                                  save_weights: "out-{joint}.textproto" } }
)";

ControllerSpec joint(const std::string& text, int j, const std::string& path = "d/t.textproto") {
  const auto src = contract::ScenarioSource::parse(text, path);
  return resolve_controller(src, contract::resolve_basics(src), j);
}

TEST(ControllerConfigTest, EachJointResolvesItsOwnEntryOrTheJointZeroOne) {
  const ControllerSpec j1 = joint(kTwoEntries, 0);
  EXPECT_EQ(j1.kind, ControllerSpec::Kind::kFixedPid);
  EXPECT_EQ(j1.label(), "fixed_pid");
  EXPECT_NEAR(j1.gains[0], -3.0 * 10.0 * 100.0, 1e-9);  // triple pole at 10 rad/s on J1 = 10
  EXPECT_FALSE(j1.centralized());
  const ControllerSpec j2 = joint(kTwoEntries, 1);
  EXPECT_EQ(j2.label(), "neuro_pid/normalized");
  EXPECT_EQ(j2.neuro.seed, 7u * 1000003u + 2u);
  EXPECT_DOUBLE_EQ(j2.neuro.dt, 0.002);
  EXPECT_EQ(j2.load_weights, "d/w/j2.textproto");  // the scenario's folder, the joint's number
  EXPECT_EQ(j2.load_weights_at, "d/t.textproto:5: controller[1].neuro_pid.load_weights");
  EXPECT_EQ(j2.save_weights, "out-2.textproto");  // the run directory's
}

TEST(ControllerConfigTest, EveryJointInOrderAsTheSupervisorResolvesThem) {
  const auto src = contract::ScenarioSource::parse(kTwoEntries, "t.textproto");
  const auto specs = resolve_controllers(src, contract::resolve_basics(src));
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_EQ(specs[0].label(), joint(kTwoEntries, 0).label());
  EXPECT_EQ(specs[1].neuro.seed, joint(kTwoEntries, 1).neuro.seed);
}

TEST(ControllerConfigTest, ComputedTorqueIsCentralized) {
  const ControllerSpec c =
      joint("name: \"t\"\nduration_s: 1\ncontroller { computed_torque { omega_rad_s: 15 } }\n", 1);
  EXPECT_TRUE(c.centralized());
  EXPECT_DOUBLE_EQ(c.ct_omega, 15.0);
}

TEST(ControllerConfigTest, AJointWithoutAnEntryOrABadEntryIsNamedWithItsLine) {
  try {
    joint("name: \"t\"\nduration_s: 1\ncontroller { joint: 1 fixed_pid {} }\n", 1);
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 2 has no controller"));
  }
  // Another joint's entry is checked too: every process refuses the same file.
  try {
    joint(
        "name: \"t\"\nduration_s: 1\ncontroller { joint: 0 fixed_pid {} }\n"
        "controller { joint: 3 fixed_pid {} }\n",
        0);
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("d/t.textproto:4: controller[1].joint: joint 3 is not in"));
  }
}

}  // namespace
}  // namespace armloop::controller
