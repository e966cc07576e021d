#include "plant_service/arm_params.h"

#include <gtest/gtest.h>

#include <limits>

#include "common/errors.h"

namespace armloop::plant {
namespace {

TEST(ArmParamsTest, DefaultsAreThePapersTwoLinkArm) {
  const ArmParams p;
  EXPECT_EQ(p.joint_count(), 2);
  EXPECT_EQ(p.link_lengths, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(p.link_masses, (std::vector<double>{10.0, 8.0}));
  EXPECT_DOUBLE_EQ(p.dt, 0.002);
  EXPECT_DOUBLE_EQ(p.gravity, 9.81);
  EXPECT_NO_THROW(p.validate());
}

struct BadCase {
  const char* name;
  void (*mutate)(ArmParams&);
  const char* message_part;
};

class ArmParamsRejectTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(ArmParamsRejectTest, RejectsWithMessageNamingTheValue) {
  ArmParams p;
  GetParam().mutate(p);
  try {
    p.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message_part), std::string::npos) << e.what();
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    BadParameters, ArmParamsRejectTest,
    ::testing::Values(
        BadCase{"zero_length", [](ArmParams& p) { p.link_lengths[0] = 0.0; }, "link_lengths[1]"},
        BadCase{"negative_length", [](ArmParams& p) { p.link_lengths[1] = -0.5; },
                "link_lengths[2]"},
        BadCase{"nan_length", [](ArmParams& p) { p.link_lengths[1] = kNaN; }, "link_lengths[2]"},
        BadCase{"zero_mass", [](ArmParams& p) { p.link_masses[0] = 0.0; }, "link_masses[1]"},
        BadCase{"negative_mass", [](ArmParams& p) { p.link_masses[1] = -8.0; }, "link_masses[2]"},
        BadCase{"mass_count", [](ArmParams& p) { p.link_masses.pop_back(); },
                "link_masses (count)"},
        BadCase{"no_links",
                [](ArmParams& p) {
                  p.link_lengths.clear();
                  p.link_masses.clear();
                },
                "link_lengths (count)"},
        BadCase{"too_many_links",
                [](ArmParams& p) {
                  p.link_lengths.assign(17, 0.1);
                  p.link_masses.assign(17, 1.0);
                },
                "link_lengths (count)"},
        BadCase{"zero_dt", [](ArmParams& p) { p.dt = 0.0; }, "dt"},
        BadCase{"inf_dt", [](ArmParams& p) { p.dt = std::numeric_limits<double>::infinity(); },
                "dt"},
        BadCase{"negative_gravity", [](ArmParams& p) { p.gravity = -9.81; }, "gravity"},
        BadCase{"friction_count", [](ArmParams& p) { p.viscous_friction = {0.1}; },
                "viscous_friction (count)"},
        BadCase{"negative_friction",
                [](ArmParams& p) {
                  p.viscous_friction = {0.1, -1.0};
                },
                "viscous_friction[2]"},
        BadCase{"drive_count", [](ArmParams& p) { p.drive_inertia = {0.1}; },
                "drive_inertia (count)"},
        BadCase{"nan_drive",
                [](ArmParams& p) {
                  p.drive_inertia = {std::numeric_limits<double>::quiet_NaN(), 0.1};
                },
                "drive_inertia[1]"},
        BadCase{"negative_drive",
                [](ArmParams& p) {
                  p.drive_inertia = {0.1, -0.2};
                },
                "drive_inertia[2]"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) {
      return std::string(param_info.param.name);
    });

}  // namespace
}  // namespace armloop::plant
