#include "controller_service/acceleration_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/errors.h"
#include "controller_service/state_archive.h"

namespace armloop::controller {
namespace {

using Features = AccelerationModel::Features;

// x = (1, sin q, cos q, q̇) of a joint wandering over its range.
Features features_at(double q, double qdot) {
  Features x = Features::Zero(kOwnFeatures);
  x << 1.0, std::sin(q), std::cos(q), qdot;
  return x;
}

// A plant in the model's own form: a = f*(x) + g* u, f* linear in x. The linear model must find
// g* and f*: NLMS on a persistently exciting regressor converges to the true parameters.
TEST(AccelerationModelTest, TheLinearModelIdentifiesTheDriftAndTheInputGain) {
  AccelerationModel::Config c;
  c.drift = AccelerationModel::Drift::kLinear;
  c.mu_output = 0.5;
  AccelerationModel model(c);
  const double g_true = 0.4;  // the arm is 2.5× heavier than the nominal inertia
  const auto f_true = [](const Features& x) { return 0.3 - 1.2 * x[1] + 0.5 * x[2] - 0.2 * x[3]; };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> q(-3.0, 3.0), qdot(-1.0, 1.0), u(-2.0, 2.0);
  for (int k = 0; k < 20000; ++k) {
    const Features x = features_at(q(rng), qdot(rng));
    const double uk = u(rng);
    ASSERT_TRUE(model.learn(x, uk, f_true(x) + g_true * uk));
  }
  EXPECT_NEAR(model.gain(), g_true, 1e-6);
  for (double qq : {-2.0, 0.0, 1.5}) {
    const Features x = features_at(qq, 0.4);
    EXPECT_NEAR(model.drift(x), f_true(x), 1e-6) << qq;
  }
}

// The network drift learns a nonlinear f* (gravity-like sin q · cos q, which no unit of the random
// start resembles): its prediction error falls well below the signal's size, and below what the
// same network with its hidden layer frozen reaches (the hidden layer's rule does its work).
TEST(AccelerationModelTest, TheNetworkLearnsANonlinearDrift) {
  const auto f_true = [](const Features& x) { return 2.0 * x[1] * x[2] + 0.5 * x[3]; };
  const auto train = [&](bool learn_hidden, double* before) {
    AccelerationModel::Config c;
    c.learn_hidden = learn_hidden;  // the other constants: the variant's defaults
    AccelerationModel model(c);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> q(-3.0, 3.0), qdot(-1.0, 1.0), u(-1.0, 1.0);
    const auto rms_error = [&](int samples) {
      double sum = 0.0;
      for (int k = 0; k < samples; ++k) {
        const Features x = features_at(q(rng), qdot(rng));
        const double uk = u(rng);
        const double e = f_true(x) + uk - (model.drift(x) + model.gain() * uk);
        sum += e * e;
      }
      return std::sqrt(sum / samples);
    };
    *before = rms_error(2000);
    for (int k = 0; k < 200000; ++k) {
      const Features x = features_at(q(rng), qdot(rng));
      const double uk = u(rng);
      EXPECT_TRUE(model.learn(x, uk, f_true(x) + uk));
    }
    return rms_error(2000);
  };
  double before = 0.0, unused = 0.0;
  const double learned = train(true, &before);
  const double frozen = train(false, &unused);
  EXPECT_LT(learned, 0.1 * before) << before << " -> " << learned;
  EXPECT_LT(learned, 0.3 * frozen) << "frozen: " << frozen << ", learned: " << learned;
}

TEST(AccelerationModelTest, TheInputGainStaysWithinItsProjection) {
  AccelerationModel::Config c;
  c.gain_min = 0.5;
  c.gain_max = 2.0;
  AccelerationModel model(c);
  const Features x = features_at(0.1, 0.0);
  for (int k = 0; k < 5000; ++k) model.learn(x, 1.0, 50.0);  // "a" far above any g ≤ 2
  EXPECT_EQ(model.gain(), 2.0);
  for (int k = 0; k < 5000; ++k) model.learn(x, 1.0, -50.0);
  EXPECT_EQ(model.gain(), 0.5);
}

TEST(AccelerationModelTest, ANonFiniteTargetIsDiscardedAndChangesNothing) {
  AccelerationModel model(AccelerationModel::Config{});
  const Features x = features_at(0.3, 0.2);
  model.learn(x, 0.5, 1.0);
  const double f = model.drift(x), g = model.gain();
  EXPECT_FALSE(model.learn(x, 0.5, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(model.learn(x, 0.5, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(model.drift(x), f);
  EXPECT_EQ(model.gain(), g);
  EXPECT_TRUE(model.all_finite());
}

// The model's weights as saved for a checkpoint: W1, then the output layer, then g.
std::vector<double> saved(const AccelerationModel& m) {
  StateCounter count;
  AccelerationModel::visit_state(m, count);
  std::vector<double> out(count.size());
  StateSaver save(out.data());
  AccelerationModel::visit_state(m, save);
  return out;
}

TEST(AccelerationModelTest, FrozenPartsDoNotMove) {
  AccelerationModel::Config c;
  c.learn_gain = false;
  c.learn_hidden = false;
  AccelerationModel model(c);
  const std::vector<double> before = saved(model);
  const Features x = features_at(0.3, 0.2);
  for (int k = 0; k < 100; ++k) model.learn(x, 1.0, 3.0);
  const std::vector<double> after = saved(model);
  const std::size_t hidden_weights = kFeedforwardHidden * kOwnFeatures;
  ASSERT_EQ(after.size(), hidden_weights + kFeedforwardHidden + 1 + 1);
  for (std::size_t i = 0; i < hidden_weights; ++i) EXPECT_EQ(after[i], before[i]) << i;
  EXPECT_EQ(after.back(), 1.0);                              // g
  EXPECT_NE(after[hidden_weights], before[hidden_weights]);  // the output layer learned
}

TEST(AccelerationModelTest, RefusesAnInputSizeOutOfRange) {
  AccelerationModel::Config c;
  c.features = 0;
  EXPECT_THROW(AccelerationModel{c}, ConfigError);
  c.features = kMaxFeatures + 1;
  EXPECT_THROW(AccelerationModel{c}, ConfigError);
}

}  // namespace
}  // namespace armloop::controller
