// CheckpointKeeper: the periodic snapshot of a controller's whole state (into a sample sized once,
// without allocating), the final one with a neuro-PID's weights in text, and the checkpoint a
// restarted controller resumes from: the latest of its run and joint, if it fits (docs/faults.md,
// "Restart and resume").
#include "controller_service/checkpoint_keeper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/errors.h"
#include "controller_service/neuro_ff.h"
#include "controller_service/neuro_pid.h"
#include "controller_service/pid_gains.h"
#include "controller_service/weights_io.h"
#include "tests/common/allocation_counter.h"
#include "tests/controller_service/joint_input_fixture.h"

namespace armloop::controller {
namespace {

constexpr std::uint64_t kRun = 0x5eed;
constexpr int kJoint = 2;

// A controller whose whole state is three numbers it adds each step's input to.
class Counter final : public JointController {
 public:
  explicit Counter(std::string name = "counter") : name_(std::move(name)) {}
  JointOutput step(const JointInput& in) override {
    for (double& x : state_) x += in.q;
    JointOutput out;
    out.u = state_[0];
    return out;
  }
  std::string name() const override { return name_; }
  std::size_t state_size() const override { return state_.size(); }
  void save_state(double* out) const override { std::copy(state_.begin(), state_.end(), out); }
  bool restore_state(const double* in, std::size_t size) override {
    if (size != state_.size() ||
        !std::all_of(in, in + size, [](double x) { return std::isfinite(x); })) {
      return false;
    }
    std::copy(in, in + size, state_.begin());
    return true;
  }
  std::vector<double> state_{1.0, 2.0, 3.0};

 private:
  std::string name_;
};

using fixtures::moving_input;

NeuroPidParams paper(std::uint64_t seed) {
  NeuroPidParams p = NeuroPidParams::paper();
  p.initial_gains = triple_pole_gains(10.0, 20.0, 0.002);
  p.nominal_inertia = 10.0;
  p.dt = 0.002;
  p.seed = seed;
  return p;
}

msg::JointCheckpoint stored(const JointController& c, std::uint32_t step, std::uint64_t run = kRun,
                            int joint = kJoint) {
  CheckpointKeeper other(c, joint, run, 250);
  return other.snapshot(c, step);
}

TEST(CheckpointKeeperTest, TheSnapshotIsTheWholeStateInASampleSizedOnce) {
  Counter c;
  CheckpointKeeper keeper(c, kJoint, kRun, 250);
  const msg::JointCheckpoint& s = keeper.snapshot(c, 250);
  EXPECT_EQ(s.joint(), kJoint);
  EXPECT_EQ(s.run_id(), kRun);
  EXPECT_EQ(s.controller().to_string(), "counter");
  EXPECT_EQ(s.step(), 250u);
  EXPECT_EQ(s.state(), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_TRUE(s.checkpoint_text().empty());  // only at the end
  const double* storage = s.state().data();
  c.step(moving_input(7));
  const std::uint64_t before = testing::allocations();
  const msg::JointCheckpoint& again = keeper.snapshot(c, 500);
  EXPECT_EQ(testing::allocations(), before);
  EXPECT_EQ(&again, &s);
  EXPECT_EQ(again.state().data(), storage);
  EXPECT_EQ(again.step(), 500u);
  EXPECT_EQ(again.state(), c.state_);
}

TEST(CheckpointKeeperTest, ANeuroPidsSnapshotAllocatesNothing) {
  NeuroPid pid(paper(1));
  CheckpointKeeper keeper(pid, kJoint, kRun, 50);
  const std::uint64_t before = testing::allocations();
  for (std::uint64_t k = 0; k < 200; ++k) {
    pid.step(moving_input(k));
    if (keeper.due(k + 1)) keeper.snapshot(pid, k + 1);
  }
  EXPECT_EQ(testing::allocations(), before);
  std::vector<double> expected(pid.state_size());
  pid.save_state(expected.data());
  EXPECT_EQ(keeper.snapshot(pid, 200).state(), expected);
}

TEST(CheckpointKeeperTest, ACheckpointIsDueEveryPeriodOfAnsweredSteps) {
  Counter c;
  const CheckpointKeeper keeper(c, kJoint, kRun, 250);  // 0.5 s at dt = 2 ms
  EXPECT_FALSE(keeper.due(1));
  EXPECT_FALSE(keeper.due(249));
  EXPECT_TRUE(keeper.due(250));
  EXPECT_FALSE(keeper.due(251));
  EXPECT_TRUE(keeper.due(500));
  const CheckpointKeeper every(c, kJoint, kRun, 1);
  EXPECT_TRUE(every.due(1));
  EXPECT_TRUE(every.due(2));
}

// A state larger than the sample's bound (neuro_ff on 14 joints: a hidden layer of 16 x 60
// weights) is refused when the controller starts, naming the sizes, not lost at its first write.
TEST(CheckpointKeeperTest, AStateLargerThanACheckpointCarriesIsRefusedAtTheStart) {
  NeuroFfParams p;
  p.gains = triple_pole_gains(1.0, 10.0, 0.002);
  p.joint_count = 14;
  const NeuroFf big(p);
  ASSERT_GT(big.state_size(), kCheckpointStateBound);
  try {
    CheckpointKeeper keeper(big, kJoint, kRun, 250);
    FAIL() << "accepted " << big.state_size() << " values";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a checkpoint carries 1024"), std::string::npos)
        << e.what();
  }
  p.inputs = FeedforwardInputs::kOwnReference;  // the way out the message names
  const NeuroFf own(p);
  EXPECT_NO_THROW(CheckpointKeeper(own, kJoint, kRun, 250));
}

TEST(CheckpointKeeperTest, TheNameIsCutToTheSamples32Characters) {
  Counter c(std::string(40, 'x'));
  CheckpointKeeper keeper(c, kJoint, kRun, 250);
  EXPECT_EQ(keeper.snapshot(c, 0).controller().to_string(), std::string(32, 'x'));
}

TEST(CheckpointKeeperTest, TheFinalSnapshotCarriesANeuroPidsWeightsInText) {
  NeuroPid pid(paper(1));
  for (std::uint64_t k = 0; k < 100; ++k) pid.step(moving_input(k));
  CheckpointKeeper keeper(pid, kJoint, kRun, 250);
  const std::uint64_t before = testing::allocations();
  const msg::JointCheckpoint& s = keeper.final_snapshot(pid, 100, "nominal");
  EXPECT_GT(testing::allocations(), before);  // the text, once at the end (and the counter counts)
  EXPECT_EQ(s.step(), 100u);
  EXPECT_EQ(s.checkpoint_text(), format_weights(pid, kJoint, "nominal"));
  EXPECT_FALSE(s.checkpoint_text().empty());
  Counter c;  // no weights to save
  CheckpointKeeper plain(c, kJoint, kRun, 250);
  EXPECT_TRUE(plain.final_snapshot(c, 100, "nominal").checkpoint_text().empty());
  EXPECT_EQ(plain.final_snapshot(c, 100, "nominal").state(), c.state_);
}

TEST(CheckpointKeeperTest, TheLatestOfThisRunAndJointIsOffered) {
  Counter c;
  CheckpointKeeper keeper(c, kJoint, kRun, 250);
  EXPECT_FALSE(keeper.has_offer());
  EXPECT_FALSE(keeper.offer(stored(c, 100, kRun + 1)));  // another run's
  EXPECT_FALSE(keeper.offer(stored(c, 100, kRun, 1)));   // another joint's
  EXPECT_FALSE(keeper.has_offer());
  EXPECT_TRUE(keeper.offer(stored(c, 100)));
  c.state_ = {4.0, 5.0, 6.0};
  EXPECT_TRUE(keeper.offer(stored(c, 150)));
  EXPECT_FALSE(keeper.offer(stored(c, 200, kRun, 1)));
  ASSERT_TRUE(keeper.has_offer());
  EXPECT_EQ(keeper.offered().step(), 150u);
  EXPECT_EQ(keeper.offered().state(), (std::vector<double>{4.0, 5.0, 6.0}));
}

TEST(CheckpointKeeperTest, RestoreTakesOnlyACheckpointThatFits) {
  Counter c;
  CheckpointKeeper keeper(c, kJoint, kRun, 250);
  EXPECT_FALSE(keeper.restore(c));  // nothing offered

  Counter other_kind("other");
  other_kind.state_ = {7.0, 8.0, 9.0};
  keeper.offer(stored(other_kind, 100));  // the same size, another layout
  EXPECT_FALSE(keeper.restore(c));
  EXPECT_EQ(c.state_, (std::vector<double>{1.0, 2.0, 3.0}));

  Counter longer;
  longer.state_ = {7.0, 8.0, 9.0, 10.0};
  keeper.offer(stored(longer, 100));  // the same name, another size
  EXPECT_FALSE(keeper.restore(c));
  EXPECT_EQ(c.state_, (std::vector<double>{1.0, 2.0, 3.0}));

  Counter same;
  same.state_ = {7.0, 8.0, 9.0};
  keeper.offer(stored(same, 100));
  EXPECT_TRUE(keeper.restore(c));
  EXPECT_EQ(c.state_, (std::vector<double>{7.0, 8.0, 9.0}));
}

TEST(CheckpointKeeperTest, ARestoredNeuroPidContinuesAsTheOneThatTookTheCheckpoint) {
  NeuroPid original(paper(1)), restarted(paper(2));  // the restart drew other initial weights
  CheckpointKeeper keeper(original, kJoint, kRun, 250);
  for (std::uint64_t k = 0; k < 250; ++k) original.step(moving_input(k));
  const msg::JointCheckpoint taken = keeper.snapshot(original, 250);
  CheckpointKeeper resumer(restarted, kJoint, kRun, 250);
  ASSERT_TRUE(resumer.offer(taken));
  ASSERT_TRUE(resumer.restore(restarted));
  EXPECT_EQ(resumer.offered().step(), 250u);  // the next step to answer
  for (std::uint64_t k = 250; k < 600; ++k) {
    const JointOutput a = original.step(moving_input(k)), b = restarted.step(moving_input(k));
    ASSERT_EQ(a.u, b.u) << k;
    ASSERT_EQ(a.k1, b.k1) << k;
  }
}

}  // namespace
}  // namespace armloop::controller
