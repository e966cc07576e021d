// Scenario files: the shipped ones load; bad ones are rejected with file:line and the field.
#include "supervisor/run_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/errors.h"

namespace armloop::supervisor {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios";

class ScenarioFile {
 public:
  explicit ScenarioFile(const std::string& text)
      : path_(fs::temp_directory_path() /
              ("armloop-scenario-" +
               std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".textproto")) {
    std::ofstream(path_) << text;
  }
  ~ScenarioFile() { fs::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string error_of(const std::string& text) {
  ScenarioFile f(text);
  try {
    load_scenario(f.path());
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    // Every message starts with the file name.
    EXPECT_THAT(msg, HasSubstr(f.path())) << msg;
    return msg.substr(f.path().size());
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return "";
}

constexpr const char* kGood = R"(name: "t"
duration_s: 1
controller { joint: 0 fixed_pid {} }
)";

TEST(RunConfigTest, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".textproto") continue;
    if (entry.path().filename().string().front() == '.') continue;  // hidden: not shipped
    EXPECT_NO_THROW(load_scenario(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 25);
}

TEST(RunConfigTest, AppliesThePapersDefaults) {
  ScenarioFile f(kGood);
  const RunConfig cfg = load_scenario(f.path());
  EXPECT_EQ(cfg.joint_count(), 2);
  EXPECT_EQ(cfg.steps, 500u);
  EXPECT_DOUBLE_EQ(cfg.dt(), 0.002);
  EXPECT_DOUBLE_EQ(cfg.transient_s, 0.5);
  EXPECT_DOUBLE_EQ(cfg.settle_band_rad, 0.01);
  // Starts on eq. 23 at rest: q_d(0) = (-0.77 - 0.8, -0.8 + 0.8).
  EXPECT_NEAR(cfg.plant.q0[0], -1.57, 1e-12);
  EXPECT_NEAR(cfg.plant.q0[1], 0.0, 1e-12);
  EXPECT_NEAR(cfg.plant.qdot0.norm(), 0.0, 1e-12);
  // fixed_pid default: triple pole at 20 rad/s on J = (10, 2).
  EXPECT_NEAR(cfg.controllers[0].gains[0], -12000.0, 1e-9);
  EXPECT_NEAR(cfg.controllers[1].gains[2], -3.0 * 2.0 * 20.0 / 0.002, 1e-9);
}

TEST(RunConfigTest, ReportsSyntaxErrorsWithLineAndColumn) {
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\nbogus_field: 3\n"), HasSubstr(":3:"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: \"x\"\n"), HasSubstr(":2:"));
  EXPECT_THAT(error_of("name: \"t\" {\n"), HasSubstr(":1:"));
}

TEST(RunConfigTest, ReportsBadValuesWithTheLineOfTheField) {
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: -1\ncontroller { fixed_pid {} }\n"),
              HasSubstr(":2: duration_s: must be in (0, 3600]"));
  EXPECT_THAT(error_of(std::string(kGood) + "events { t_s: 5 payload { mass_kg: 1 } }\n"),
              HasSubstr(":4: events[0].t_s"));
  EXPECT_THAT(error_of(std::string(kGood) + "events { t_s: 0.5 payload { mass_kg: -1 } }\n"),
              HasSubstr(":4: events[0].payload.mass_kg: must be >= 0 kg"));
  EXPECT_THAT(error_of(std::string(kGood) + "events { t_s: 0.5 }\n"),
              HasSubstr(":4: events[0]: no action"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\narm {\n  links { length_m: 0.5 mass_kg: 2 }\n"
                       "  links { length_m: -1 mass_kg: 2 }\n}\n"
                       "controller { fixed_pid {} }\n"),
              HasSubstr(":5: arm.links[1].length_m: must be > 0 m"));
  EXPECT_THAT(error_of(std::string(kGood) + "transient_s: 2\n"), HasSubstr(":4: transient_s"));
  EXPECT_THAT(error_of(std::string(kGood) + "torque_limit: 0\n"), HasSubstr(":4: torque_limit"));
  EXPECT_THAT(error_of(std::string(kGood) + "measurement { q_noise_rad: -1 }\n"),
              HasSubstr(":4: measurement.q_noise_rad"));
  EXPECT_THAT(error_of(std::string(kGood) + "initial { offset_rad: [1, 2, 3] }\n"),
              HasSubstr(":4: initial.offset_rad: expected 2 values"));
}

TEST(RunConfigTest, ReportsControllerProblemsNamingTheJoint) {
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ncontroller { joint: 1 fixed_pid {} }\n"),
              HasSubstr("joint 2 has no controller"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ncontroller { joint: 3 fixed_pid {} }\n"),
              HasSubstr(":3: controller[0].joint: joint 3 is not in the 2-joint arm"));
  EXPECT_THAT(error_of(std::string(kGood) + "controller { joint: 0 fixed_pid {} }\n"),
              HasSubstr(":4: controller[1].joint: a second entry for joint 0"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ncontroller { joint: 0 }\n"),
              HasSubstr(":3: controller[0]: no controller kind"));
  EXPECT_THAT(
      error_of("name: \"t\"\nduration_s: 1\ncontroller { neuro_pid { variant: \"magic\" } }\n"),
      HasSubstr(":3: controller[0].neuro_pid.variant: unknown variant 'magic'"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ncontroller { neuro_pid { alpha_u: -1 } }\n"),
              HasSubstr(":3: controller[0].neuro_pid: neuro_pid.alpha_u: must be finite and > 0"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ncontroller { neuro_pid {\n"
                       "  option { key: \"gain_sign\" value: \"up\" } } }\n"),
              HasSubstr("gain_sign: unknown option 'up'"));
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\ncontroller { fixed_pid { gains {\n"
                       "  omega_rad_s: 0 } } }\n"),
              HasSubstr("controller[0].fixed_pid.gains.omega_rad_s: must be > 0"));
}

TEST(RunConfigTest, RejectsAMissingFileAndAMissingReferenceForOtherArms) {
  EXPECT_THROW(load_scenario("/nonexistent/armloop.textproto"), ConfigError);
  EXPECT_THAT(error_of("name: \"t\"\nduration_s: 1\narm { links { length_m: 1 mass_kg: 1 } }\n"
                       "controller { fixed_pid {} }\n"),
              HasSubstr("reference: required for a 1-link arm"));
}

}  // namespace
}  // namespace armloop::supervisor
