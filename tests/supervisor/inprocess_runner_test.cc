// The in-process runner: deterministic, events at their exact step, records what it applied.
#include "supervisor/inprocess_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include <Eigen/LU>

#include "controller_service/controller_factory.h"
#include "plant_service/arm_dynamics.h"
#include "run_contract/scenario_file.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"

namespace armloop::supervisor {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios";

RunRecord run_config(const RunConfig& cfg) {
  ControllerSet controllers;
  for (int i = 0; i < cfg.joint_count(); ++i)
    controllers.push_back(
        controller::make_controller(cfg.controllers.at(static_cast<std::size_t>(i)), cfg.arm, i));
  RunRecord record;
  run_inprocess(cfg, controllers, record);
  return record;
}

RunRecord run(const std::string& scenario) {
  return run_config(load_scenario((kScenarios / scenario).string()));
}

bool bitwise_equal(const RunRecord& a, const RunRecord& b) {
  if (a.joints.size() != b.joints.size() || a.steps.size() != b.steps.size()) return false;
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    const JointRow &x = a.joints[i], &y = b.joints[i];
    const double xs[] = {x.q, x.qdot, x.q_meas, x.qdot_meas, x.q_d, x.q_hat, x.u, x.k1, x.k2, x.k3};
    const double ys[] = {y.q, y.qdot, y.q_meas, y.qdot_meas, y.q_d, y.q_hat, y.u, y.k1, y.k2, y.k3};
    if (std::memcmp(xs, ys, sizeof xs) != 0 || x.adapt != y.adapt) return false;
  }
  return true;
}

TEST(InProcessRunnerTest, TwoRunsOfAScenarioGiveIdenticalRecords) {
  for (const char* s : {"payload.textproto", "payload-normalized.textproto", "noisy.textproto",
                        "mismatch-computed_torque.textproto"}) {
    EXPECT_TRUE(bitwise_equal(run(s), run(s))) << s;
  }
}

TEST(InProcessRunnerTest, AppliesPayloadEventsAtTheirExactStep) {
  const RunRecord r = run("payload-fixed_pid.textproto");
  ASSERT_EQ(r.steps.size(), 2400u);
  // Pick at 2.0 s = step 1000, drop at 4.2 s = step 2100.
  EXPECT_EQ(r.steps[999].payload_kg, 0.0);
  EXPECT_EQ(r.steps[1000].payload_kg, 8.0);
  EXPECT_EQ(r.steps[2099].payload_kg, 8.0);
  EXPECT_EQ(r.steps[2100].payload_kg, 0.0);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].step, 1000u);
  EXPECT_EQ(r.events[1].step, 2100u);
}

TEST(InProcessRunnerTest, EachJointIsLimitedToItsOwnTorqueLimit) {
  // Unlimited, joint 2 needs up to 6 N·m here (joint 1: over 100): joint 2 limited to 3.
  const std::string path = (kScenarios / "payload-fixed_pid.textproto").string();
  const RunConfig cfg = parse_scenario(contract::read_scenario_text(path), path, std::nullopt,
                                       [](scenario::Scenario& s) {
                                         s.add_torque_limits_nm(1000);
                                         s.add_torque_limits_nm(3);
                                       });
  const RunRecord r = run_config(cfg);
  double max_u[2] = {0, 0};
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    for (int j = 0; j < 2; ++j) max_u[j] = std::max(max_u[j], std::abs(r.at(k, j).u));
  }
  EXPECT_GT(max_u[0], 20.0);        // joint 1 not held to joint 2's limit
  EXPECT_DOUBLE_EQ(max_u[1], 3.0);  // joint 2 reaches its own, and never passes it
}

TEST(InProcessRunnerTest, TheTrueSensitivityIsHalfDtSquaredTimesTheInverseInertia) {
  // Over one zero-order-hold step q(k+1) ≈ q + q̇ dt + ½ dt² M⁻¹(τ - C q̇ - G), so
  // ∂q_i(k+1)/∂u_i(k) ≈ ½ dt² (M⁻¹)_ii > 0 (M is positive definite), up to O(dt³) terms.
  const RunRecord r = run("nominal-fixed_pid.textproto");
  const plant::ArmDynamics dyn{plant::ArmParams{}};
  for (std::size_t k = 0; k < r.steps.size(); k += 97) {
    JointVector q(2);
    q << r.at(k, 0).q, r.at(k, 1).q;
    const JointMatrix m_inv = dyn.mass_matrix(q, 0.0).inverse();
    for (int i = 0; i < 2; ++i) {
      const double expected = 0.5 * 0.002 * 0.002 * m_inv(i, i);
      EXPECT_GT(r.at(k, i).sens_true, 0.0) << k;
      EXPECT_NEAR(r.at(k, i).sens_true, expected, 0.02 * expected)
          << "step " << k << " joint " << i;
    }
  }
}

TEST(InProcessRunnerTest, NoiseReachesTheControllersButNotTheTrueState) {
  const RunRecord noisy = run("noisy-fixed_pid.textproto");
  double max_diff = 0.0;
  for (const auto& row : noisy.joints) max_diff = std::max(max_diff, std::abs(row.q_meas - row.q));
  EXPECT_GT(max_diff, 1e-5);
  EXPECT_LT(max_diff, 2e-4);  // σ = 2e-5 plus half a quantum of 4.8e-5: never near 2e-4
}

}  // namespace
}  // namespace armloop::supervisor
