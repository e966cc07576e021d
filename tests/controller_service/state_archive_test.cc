// Checkpoint and resume: a controller restored from another's snapshot continues bit for bit as
// the original would have (every evolving field is in the state), and bad snapshots are refused.
#include "controller_service/state_archive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "controller_service/fixed_pid.h"
#include "controller_service/neuro_pid.h"
#include "controller_service/pid_gains.h"
#include "tests/controller_service/joint_input_fixture.h"

namespace armloop::controller {
namespace {

using fixtures::moving_input;

NeuroPidParams params(const char* variant, std::uint64_t seed) {
  NeuroPidParams p =
      std::string(variant) == "paper" ? NeuroPidParams::paper() : NeuroPidParams::normalized();
  p.initial_gains = triple_pole_gains(10.0, 20.0, 0.002);
  p.nominal_inertia = 10.0;
  p.dt = 0.002;
  p.seed = seed;
  return p;
}

void expect_same(const JointOutput& a, const JointOutput& b, std::uint64_t k) {
  EXPECT_EQ(a.u, b.u) << k;
  EXPECT_EQ(a.k1, b.k1) << k;
  EXPECT_EQ(a.k3, b.k3) << k;
  EXPECT_EQ(a.adaptation_active, b.adaptation_active) << k;
  if (!std::isnan(a.q_hat_next)) {
    EXPECT_EQ(a.q_hat_next, b.q_hat_next) << k;
  }
}

template <class Controller>
void resume_matches_uninterrupted(Controller& original, Controller& resumed) {
  for (std::uint64_t k = 0; k < 300; ++k) original.step(moving_input(k));
  std::vector<double> snapshot(original.state_size());
  original.save_state(snapshot.data());
  ASSERT_TRUE(resumed.restore_state(snapshot.data(), snapshot.size()));
  for (std::uint64_t k = 300; k < 900; ++k) {
    expect_same(original.step(moving_input(k)), resumed.step(moving_input(k)), k);
  }
  EXPECT_EQ(original.guard_events(), resumed.guard_events());
}

TEST(StateArchiveTest, NeuroPidPaperResumesBitForBit) {
  NeuroPid a(params("paper", 1)), b(params("paper", 2));  // b starts from other weights
  EXPECT_GT(a.state_size(), 200u);
  resume_matches_uninterrupted(a, b);
}

TEST(StateArchiveTest, NeuroPidNormalizedResumesBitForBit) {
  NeuroPid a(params("normalized", 1)), b(params("normalized", 7));
  resume_matches_uninterrupted(a, b);
}

TEST(StateArchiveTest, FixedPidResumesWithItsIntegral) {
  const PidGains k = triple_pole_gains(10.0, 20.0, 0.002);
  FixedPid a(k), b(k);
  EXPECT_EQ(a.state_size(), 3u + 3u + 2u);  // started, Σε, ε(k-1); h (3); last u, guard count
  resume_matches_uninterrupted(a, b);
}

TEST(StateArchiveTest, WithoutTheStateAResumedControllerDiffers) {
  // The check above is not vacuous: skipping the restore changes the torques.
  NeuroPid a(params("paper", 1)), b(params("paper", 1));
  for (std::uint64_t k = 0; k < 300; ++k) a.step(moving_input(k));
  EXPECT_NE(a.step(moving_input(300)).u, b.step(moving_input(300)).u);
}

TEST(StateArchiveTest, RefusesSnapshotsThatDoNotFit) {
  NeuroPid a(params("paper", 1));
  std::vector<double> snapshot(a.state_size());
  a.save_state(snapshot.data());
  EXPECT_FALSE(a.restore_state(snapshot.data(), snapshot.size() - 1));
  snapshot[3] = std::numeric_limits<double>::quiet_NaN();
  const double u_before = NeuroPid(params("paper", 1)).step(moving_input(0)).u;
  EXPECT_FALSE(a.restore_state(snapshot.data(), snapshot.size()));
  EXPECT_EQ(a.step(moving_input(0)).u, u_before);  // unchanged by the refused restore
}

}  // namespace
}  // namespace armloop::controller
