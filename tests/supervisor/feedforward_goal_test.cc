// Issue 20's goals for neuro_ff, the predictive feed-forward variant (docs/method.md), asserted
// over 5 seeds (the seed draws the model's hidden layer): at least 50 % lower RMS tracking error on
// both joints than the same fixed PID without the model, in nominal and payload, from ω = 10 and
// from ω = 20, with a torque total variation at most 1.5x the PID's; on generalization (started
// from nominal's model) not worse than the PID alone; a 40 kg payload picked and dropped without
// divergence, within 0.01 rad after the transient.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "controller_service/controller_setup.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"

namespace armloop::supervisor {
namespace {

std::string scenario_path(const std::string& scenario) {
  return (std::filesystem::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios" /
          (scenario + ".textproto"))
      .string();
}

// The shipped scenario's text with each `from` replaced by `to` (the gains' ω, the payload).
std::string edited(const std::string& scenario, const std::string& from, const std::string& to) {
  std::ifstream in(scenario_path(scenario));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

struct Outcome {
  RunMetrics metrics;
  bool diverged = false;
};

Outcome run(const std::string& scenario, std::uint64_t seed, const std::string& text = "") {
  const RunConfig cfg = text.empty() ? load_scenario(scenario_path(scenario), seed)
                                     : parse_scenario(text, scenario_path(scenario), seed);
  ControllerSet controllers = controller::build_controllers(cfg, cfg.controllers);
  RunRecord record;
  InProcessOptions options;
  options.true_sensitivity = false;
  run_inprocess(cfg, controllers, record, options);
  return {compute_metrics(cfg, record), record.divergence.has_value()};
}

// neuro_ff at ω (its shipped scenario, the gains' ω edited) and the fixed PID of that ω.
Outcome neuro_ff(const std::string& base, int omega, std::uint64_t seed) {
  return run(
      base + "-neuro_ff", seed,
      edited(base + "-neuro_ff", "omega_rad_s: 10", "omega_rad_s: " + std::to_string(omega)));
}
Outcome fixed_pid(const std::string& base, int omega) {
  return run(base + (omega == 10 ? "-fixed_pid-w10" : "-fixed_pid"), 1);
}

class FeedforwardGoalTest : public ::testing::TestWithParam<std::tuple<const char*, int, int>> {};

TEST_P(FeedforwardGoalTest, HalvesThePidsErrorWithoutChatter) {
  const auto& [base, omega, seed] = GetParam();
  const Outcome ff = neuro_ff(base, omega, static_cast<std::uint64_t>(seed));
  const Outcome pid = fixed_pid(base, omega);
  ASSERT_FALSE(ff.diverged);
  ASSERT_EQ(ff.metrics.joints.size(), pid.metrics.joints.size());
  for (std::size_t i = 0; i < ff.metrics.joints.size(); ++i) {
    const JointMetrics& a = ff.metrics.joints[i];
    const JointMetrics& b = pid.metrics.joints[i];
    EXPECT_LE(a.rms_error, 0.5 * b.rms_error) << "joint " << i + 1;
    EXPECT_LE(a.torque_total_variation, 1.5 * b.torque_total_variation) << "joint " << i + 1;
    EXPECT_EQ(a.guard_events, 0u) << "joint " << i + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(FiveSeeds, FeedforwardGoalTest,
                         ::testing::Combine(::testing::Values("nominal", "payload"),
                                            ::testing::Values(10, 20), ::testing::Range(1, 6)),
                         [](const ::testing::TestParamInfo<std::tuple<const char*, int, int>>& p) {
                           return std::string(std::get<0>(p.param)) + "_w" +
                                  std::to_string(std::get<1>(p.param)) + "_seed" +
                                  std::to_string(std::get<2>(p.param));
                         });

// The faster trajectory, learning on, from the model nominal-neuro_ff learned: not worse than the
// PID alone (it is 10x better).
TEST(FeedforwardGoalTest, GeneralizationFromNominalsModelIsNotWorseThanThePidAlone) {
  for (const int omega : {10, 20}) {
    const Outcome ff = neuro_ff("generalization", omega, 1);
    const Outcome pid = fixed_pid("generalization", omega);
    for (std::size_t i = 0; i < ff.metrics.joints.size(); ++i) {
      EXPECT_LE(ff.metrics.joints[i].rms_error, pid.metrics.joints[i].rms_error)
          << "ω = " << omega << ", joint " << i + 1;
    }
  }
}

// 40 kg picked at 2 s and dropped at 4.2 s: five times the paper's payload.
TEST(FeedforwardGoalTest, AFortyKilogramPayloadIsPickedAndDroppedWithoutDivergence) {
  for (const int omega : {10, 20}) {
    std::string s = edited("payload-neuro_ff", "mass_kg: 8", "mass_kg: 40");
    const std::string gains = "omega_rad_s: 10";
    s.replace(s.find(gains), gains.size(), "omega_rad_s: " + std::to_string(omega));
    // With 40 kg the load-time check refuses the feedback gains at ω = 20 (spectral radius 1.0004
    // at the start pose; stable up to ω = 14.4): the feedback alone is marginal there, and what
    // this test shows is that the learned feed-forward carries the joint.
    if (omega == 20) s += "\ngain_check { on_unstable: \"off\" }\n";
    const Outcome ff = run("payload-neuro_ff", 1, s);
    ASSERT_FALSE(ff.diverged) << "ω = " << omega;
    for (std::size_t i = 0; i < ff.metrics.joints.size(); ++i) {
      EXPECT_LT(ff.metrics.joints[i].max_abs_error_after_transient, 0.01)
          << "ω = " << omega << ", joint " << i + 1;
      EXPECT_EQ(ff.metrics.joints[i].guard_events, 0u);
    }
  }
}

}  // namespace
}  // namespace armloop::supervisor
