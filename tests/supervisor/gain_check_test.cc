// The load-time gain check on whole scenarios: the shipped paper scenarios pass, the 6-link arm
// at ω = 10 is refused at the joint its run diverges on (tests/supervisor/distributed_test.sh,
// `diverged`: joint 3), with file:line; the largest stable ω it reports is stable and 2 % more is
// not; `on_unstable: off` runs it anyway.
#include "supervisor/gain_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "common/errors.h"
#include "run_contract/scenario_file.h"

namespace armloop::supervisor {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios";

std::string text_of(const std::string& name) {
  return contract::read_scenario_text((kScenarios / (name + ".textproto")).string());
}

// The scenario with every `omega_rad_s: 5` made `omega` and the check as `mode`.
RunConfig arm6(const std::string& omega, const std::string& mode) {
  std::string text = text_of("arm6-payload-fixed_pid");
  const std::string from = "omega_rad_s: 5";
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + 1)) {
    text.replace(at, from.size(), "omega_rad_s: " + omega);
  }
  return parse_scenario(text, "arm6.textproto", std::nullopt, [&](scenario::Scenario& s) {
    s.mutable_gain_check()->set_on_unstable(mode);
  });
}

TEST(GainCheck, ThePaperScenariosAreStable) {
  for (const char* name : {"nominal", "payload", "mismatch", "payload-fixed_pid",
                           "payload-normalized", "payload-neuro_ff", "generalization"}) {
    const RunConfig cfg = parse_scenario(text_of(name), name);
    const GainCheckReport r = check_gains(cfg, 0.1);
    EXPECT_TRUE(r.checked) << name;
    EXPECT_TRUE(r.stable()) << name << ": " << r.worst.spectral_radius;
    EXPECT_LT(r.worst.spectral_radius, 1.0) << name;
  }
}

TEST(GainCheck, ComputedTorqueIsNotChecked) {
  const RunConfig cfg = parse_scenario(text_of("payload-computed_torque"), "ct");
  const GainCheckReport r = check_gains(cfg, 0.1);
  EXPECT_FALSE(r.checked);
  EXPECT_THAT(r.not_checked_because, HasSubstr("computed_torque"));
}

TEST(GainCheck, TheSixLinkArmAtOmega10IsRefusedAtJoint3WithItsLine) {
  try {
    arm6("10", "refuse");
    FAIL() << "not refused";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    // The controller entry's line (the file's only one).
    EXPECT_THAT(m, HasSubstr("arm6.textproto:"));
    EXPECT_THAT(m, HasSubstr("controller[0]: the PID gains are unstable at dt = 0.002 s"));
    EXPECT_THAT(m, HasSubstr("a mode led by joint 3"));
    EXPECT_THAT(m, HasSubstr("gain_check.on_unstable: off"));
  }
  // What the run itself does (distributed_test.sh, `diverged`: joint 3 at step 58).
  const RunConfig cfg = arm6("10", "off");
  const GainCheckReport r = check_gains(cfg, 0.1);
  EXPECT_FALSE(r.stable());
  EXPECT_EQ(r.worst.leading_joint, 2);
  EXPECT_GT(r.worst.spectral_radius, 1.1);
}

TEST(GainCheck, TheLargestStableOmegaIsStableAndTwoPercentMoreIsNot) {
  // The paper's arm with gains far beyond what dt = 2 ms allows.
  std::string text = text_of("payload-fixed_pid");
  const RunConfig base =
      parse_scenario(text, "p.textproto", std::nullopt, [](scenario::Scenario& s) {
        s.mutable_gain_check()->set_on_unstable("off");
        for (auto& c : *s.mutable_controller()) {
          c.mutable_fixed_pid()->mutable_gains()->set_omega_rad_s(400);
        }
      });
  const GainCheckReport r = check_gains(base, 0.1);
  ASSERT_FALSE(r.stable());
  ASSERT_TRUE(r.stable_omega_scale.has_value());
  const double c = *r.stable_omega_scale;
  EXPECT_GT(c, 0.01);
  EXPECT_LT(c, 1.0);
  for (const auto& [scale, stable] : {std::pair{c, true}, std::pair{1.02 * c, false}}) {
    const RunConfig scaled =
        parse_scenario(text, "p.textproto", std::nullopt, [&](scenario::Scenario& s) {
          s.mutable_gain_check()->set_on_unstable("off");
          for (auto& e : *s.mutable_controller()) {
            e.mutable_fixed_pid()->mutable_gains()->set_omega_rad_s(400 * scale);
          }
        });
    EXPECT_EQ(check_gains(scaled, 0.1).stable(), stable) << scale;
  }
  // The refusal says it.
  EXPECT_THAT(describe_unstable_gains(r, base), HasSubstr("the largest stable ω is "));
}

TEST(GainCheck, HandSetGainsAreCheckedButNoOmegaIsSearched) {
  const RunConfig cfg = parse_scenario(text_of("payload-fixed_pid"), "p.textproto", std::nullopt,
                                       [](scenario::Scenario& s) {
                                         s.mutable_gain_check()->set_on_unstable("off");
                                         for (auto& c : *s.mutable_controller()) {
                                           c.mutable_fixed_pid()->mutable_gains()->set_k3(-1e7);
                                         }
                                       });
  const GainCheckReport r = check_gains(cfg, 0.1);
  EXPECT_FALSE(r.stable());
  EXPECT_FALSE(r.stable_omega_scale.has_value());
  EXPECT_THAT(describe_unstable_gains(r, cfg), HasSubstr("set by hand"));
}

TEST(GainCheck, TheHeaviestDesignPlacesTheGainsOnTheLargestDiagonalInertia) {
  // design_inertia "heaviest" (the controller's own resolution, run_contract) against the
  // check's inertia table (computed apart, supervisor/loop_stability.cc).
  const RunConfig cfg = parse_scenario(
      text_of("arm3-payload-fixed_pid"), "h.textproto", std::nullopt, [](scenario::Scenario& s) {
        for (auto& c : *s.mutable_controller()) {
          c.mutable_fixed_pid()->mutable_gains()->set_design_inertia("heaviest");
        }
      });
  const GainCheckReport r = check_gains(cfg, 0.1);
  ASSERT_TRUE(r.stable());
  for (int j = 0; j < cfg.joint_count(); ++j) {
    const double max = r.inertia[static_cast<std::size_t>(j)].diagonal_max;
    EXPECT_NEAR(cfg.controllers[static_cast<std::size_t>(j)].design.inertia, max, 1e-9 * max) << j;
    EXPECT_GT(max, cfg.nominal_inertia[j]) << j;  // heavier than at the start pose (the payload)
  }
  try {
    parse_scenario(text_of("arm3-payload-fixed_pid"), "h.textproto", std::nullopt,
                   [](scenario::Scenario& s) {
                     for (auto& c : *s.mutable_controller()) {
                       c.mutable_fixed_pid()->mutable_gains()->set_design_inertia("lightest");
                     }
                   });
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("design_inertia: unknown value 'lightest' (start or heaviest)"));
  }
}

TEST(GainCheck, AnUnknownModeIsRefused) {
  try {
    parse_scenario(text_of("payload"), "p.textproto", std::nullopt,
                   [](scenario::Scenario& s) { s.mutable_gain_check()->set_on_unstable("warn"); });
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("gain_check.on_unstable: unknown value 'warn' (refuse or off)"));
  }
}

TEST(GainCheck, TheSamplePeriodIsTheScenariosAndTheReportSaysIt) {
  const RunConfig dflt = parse_scenario(text_of("payload"), "p.textproto");
  EXPECT_EQ(dflt.gain_sample_period_s, 0.1);
  const RunConfig cfg = parse_scenario(
      text_of("payload"), "p.textproto", std::nullopt,
      [](scenario::Scenario& s) { s.mutable_gain_check()->set_sample_period_s(0.7); });
  EXPECT_EQ(cfg.gain_sample_period_s, 0.7);
  const GainCheckReport r = check_gains(cfg, cfg.gain_sample_period_s);
  EXPECT_EQ(r.sample_period_s, 0.7);
  EXPECT_THAT(format_gain_report(cfg, r, {}), HasSubstr("kg, the reference every 0.7 s\n"));
}

}  // namespace
}  // namespace armloop::supervisor
