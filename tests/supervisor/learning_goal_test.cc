// Issue 3's goal for the normalized neuro-PID, asserted over 5 seeds (the seed draws the networks'
// initial weights and, in `noisy`, the measurement noise): from the weaker initial gains ω = 10
// rad/s it lowers fixed_pid's (ω = 10) RMS tracking error by at least 20 % on both joints in
// nominal, payload and noisy, with a torque total variation at most 1.5x fixed_pid's, and is not
// worse on generalization. Mismatch is not part of the goal; its row guards against the gain
// chatter coming back (22x / 56x fixed_pid's TV before the band stop rule). It measures 1.505x /
// 1.263x, so its bound is 1.51x: joint 1 sits just above the goal's 1.5x, and docs/method.md says
// so.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "controller_service/controller_setup.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"

namespace armloop::supervisor {
namespace {

RunMetrics run(const std::string& scenario, std::uint64_t seed) {
  const auto path = std::filesystem::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios" /
                    (scenario + ".textproto");
  const RunConfig cfg = load_scenario(path.string(), seed);
  ControllerSet controllers = controller::build_controllers(cfg, cfg.controllers);
  RunRecord record;
  InProcessOptions options;
  options.true_sensitivity = false;
  run_inprocess(cfg, controllers, record, options);
  return compute_metrics(cfg, record);
}

struct Goal {
  const char* scenario;
  double max_rms_ratio;  // RMS(normalized) / RMS(fixed_pid ω = 10), per joint
  double max_tv_ratio;   // TV(u) of the same pair, per joint
};

class LearningGoalTest : public ::testing::TestWithParam<std::tuple<Goal, int>> {};

TEST_P(LearningGoalTest, NormalizedBeatsTheWeakerFixedPidWithoutChatter) {
  const auto& [goal, seed] = GetParam();
  const std::string base = goal.scenario;
  const RunMetrics learned = run(base + "-normalized", static_cast<std::uint64_t>(seed));
  const RunMetrics fixed = run(base + "-fixed_pid-w10", static_cast<std::uint64_t>(seed));
  ASSERT_EQ(learned.joints.size(), fixed.joints.size());
  for (std::size_t i = 0; i < learned.joints.size(); ++i) {
    const JointMetrics& a = learned.joints[i];
    const JointMetrics& b = fixed.joints[i];
    EXPECT_LE(a.rms_error, goal.max_rms_ratio * b.rms_error) << "joint " << i + 1;
    EXPECT_LE(a.torque_total_variation, goal.max_tv_ratio * b.torque_total_variation)
        << "joint " << i + 1;
    EXPECT_EQ(a.guard_events, 0u) << "joint " << i + 1;
  }
}

// Mismatch: a chatter guard only; its RMS is +0.4 % / -6 % of fixed_pid's (docs/method.md).
constexpr Goal kGoals[] = {{"nominal", 0.8, 1.5},
                           {"payload", 0.8, 1.5},
                           {"noisy", 0.8, 1.5},
                           {"generalization", 1.0, 1.5},
                           {"mismatch", INFINITY, 1.51}};

INSTANTIATE_TEST_SUITE_P(FiveSeeds, LearningGoalTest,
                         ::testing::Combine(::testing::ValuesIn(kGoals), ::testing::Range(1, 6)),
                         [](const ::testing::TestParamInfo<std::tuple<Goal, int>>& param_info) {
                           return std::string(std::get<0>(param_info.param).scenario) + "_seed" +
                                  std::to_string(std::get<1>(param_info.param));
                         });

}  // namespace
}  // namespace armloop::supervisor
