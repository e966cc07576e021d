// The plant's part of a run: it resolves from the scenario without the controllers' section.
#include "plant_service/plant_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"

namespace armloop::plant {
namespace {

using ::testing::HasSubstr;

PlantConfig plant_part(const std::string& text) {
  const auto src = contract::ScenarioSource::parse(text, "t.textproto");
  return resolve_plant_config(src, contract::resolve_basics(src));
}

std::string error_of(const std::string& text) {
  try {
    plant_part(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantConfigTest, StartsOnTheReferenceAtRestWithThePapersBrakes) {
  const PlantConfig p = plant_part("name: \"t\"\nduration_s: 1\n");
  EXPECT_NEAR(p.q0[0], -1.57, 1e-12);
  EXPECT_NEAR(p.q0[1], 0.0, 1e-12);
  EXPECT_NEAR(p.qdot0.norm(), 0.0, 1e-12);
  EXPECT_EQ(p.safe_hold.fallback, Fallback::kBrake);
  // A 10 rad/s pole pair on the nominal inertias (10, 2) kg·m².
  EXPECT_DOUBLE_EQ(p.safe_hold.brake_damping[0], 200.0);
  EXPECT_DOUBLE_EQ(p.safe_hold.brake_damping[1], 40.0);
  EXPECT_EQ(p.safe_hold.hold_max_steps, 250u);
  EXPECT_EQ(p.safe_hold.torque_limits, JointVector::Constant(2, 1e6));
  EXPECT_TRUE(p.tolerates_loss());
  EXPECT_FALSE(p.lockstep_timeout_s);
  EXPECT_FALSE(p.measurement.any());
}

TEST(PlantConfigTest, OffsetsEventsAndFaultsAsWritten) {
  const PlantConfig p = plant_part(R"(name: "t"
duration_s: 5
arm { initial_payload_kg: 2 }
initial { offset_rad: [0.3, -0.3] }
events { t_s: 4.2 payload { mass_kg: 0 } }
events { t_s: 2 payload { mass_kg: 8 } }
measurement { q_noise_rad: 1e-4 }
torque_limit: 300
faults { on_loss: "end" fallback: "hold" lockstep_timeout_s: 0.1 detect_periods: 5 }
controller { joint: 9 }
)");
  EXPECT_DOUBLE_EQ(p.initial_payload_kg, 2.0);
  EXPECT_NEAR(p.q0[0], -1.57 + 0.3, 1e-12);
  EXPECT_NEAR(p.q0[1], -0.3, 1e-12);
  ASSERT_EQ(p.events.size(), 2u);
  EXPECT_EQ(p.events[0].step, 1000u);
  EXPECT_DOUBLE_EQ(p.events[0].value, 8.0);
  EXPECT_EQ(p.events[1].step, 2100u);
  EXPECT_TRUE(p.measurement.any());
  EXPECT_FALSE(p.tolerates_loss());
  EXPECT_EQ(p.safe_hold.fallback, Fallback::kHold);
  EXPECT_EQ(p.safe_hold.loss_after_steps, 5u);
  EXPECT_EQ(p.safe_hold.torque_limits, JointVector::Constant(2, 300.0));
  EXPECT_DOUBLE_EQ(*p.lockstep_timeout_s, 0.1);
}

TEST(PlantConfigTest, RejectsBadValuesWithTheLineOfTheField) {
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n fallback: \"coast\"\n}\n"),
              HasSubstr("t.textproto:4: faults.fallback: unknown fallback 'coast'"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n lockstep_timeout_s: 0.0004\n}\n"),
              HasSubstr(":4: faults.lockstep_timeout_s: must be in [0.001, 600] s"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nfaults {\n brake_damping: [1]\n}\n"),
              HasSubstr(":4: faults.brake_damping: one value per joint (2)"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\narm {\n initial_payload_kg: -1\n}\n"),
              HasSubstr(":4: arm.initial_payload_kg: must be >= 0 kg"));
}

}  // namespace
}  // namespace armloop::plant
