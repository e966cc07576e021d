#include "controller_service/acceleration_model.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/errors.h"

namespace armloop::controller {

AccelerationModel::AccelerationModel(const Config& config) : config_(config) {
  if (config_.features < 1 || config_.features > kMaxFeatures) {
    throw ConfigError("acceleration model: " + std::to_string(config_.features) + " features (1.." +
                      std::to_string(kMaxFeatures) + ")");
  }
  const int n = config_.features;
  w1_.resize(kFeedforwardHidden, n);
  const int outputs = config_.drift == Drift::kNetwork ? kFeedforwardHidden + 1 : n;
  w2_ = OutputWeights::Zero(outputs);  // f starts at 0: the feed-forward is the nominal J q̈_d
  phi_ = OutputWeights::Zero(outputs);
  std::mt19937_64 rng(config_.seed);
  const double s = config_.init_weight_scale / std::sqrt(static_cast<double>(n));
  std::uniform_real_distribution<double> u(-s, s);
  for (Eigen::Index i = 0; i < w1_.size(); ++i) w1_.data()[i] = u(rng);
}

const AccelerationModel::OutputWeights& AccelerationModel::regressor(const Features& x) {
  if (config_.drift == Drift::kLinear) {
    phi_ = x;
    return phi_;
  }
  hidden_.noalias() = w1_ * x;
  hidden_ = hidden_.array().tanh();
  phi_.head<kFeedforwardHidden>() = hidden_;
  phi_[kFeedforwardHidden] = 1.0;
  return phi_;
}

double AccelerationModel::drift(const Features& x) { return w2_.dot(regressor(x)); }

bool AccelerationModel::learn(const Features& x, double u, double a) {
  const double predicted = drift(x) + gain_ * u;
  const double e = a - predicted;
  // NLMS on the output layer and g together: the step is μ e φ / (1 + |φ|² + u²), so that its
  // size does not depend on the units of the regressor.
  const double norm = 1.0 + phi_.squaredNorm() + (config_.learn_gain ? u * u : 0.0);
  const double step = config_.mu_output * e / norm;
  const double new_gain =
      config_.learn_gain ? std::clamp(gain_ + step * u, config_.gain_min, config_.gain_max) : gain_;
  if (!std::isfinite(step) || !std::isfinite(new_gain)) return false;
  if (config_.drift == Drift::kNetwork && config_.learn_hidden) {
    // Back-propagated: ∂f/∂W1_lr = W2_l (1 − h_l²) x_r; normalized by |δ|²|x|².
    Hidden delta = w2_.head<kFeedforwardHidden>().array() * (1.0 - hidden_.array().square());
    const double scale = config_.mu_hidden * e / (1.0 + delta.squaredNorm() * x.squaredNorm());
    if (!std::isfinite(scale)) return false;
    w1_.noalias() += (scale * delta) * x.transpose();
  }
  w2_ += step * phi_;
  gain_ = new_gain;
  return true;
}

bool AccelerationModel::restore(const HiddenWeights& w1, const OutputWeights& w2, double gain) {
  if (w1.rows() != w1_.rows() || w1.cols() != w1_.cols() || w2.size() != w2_.size() ||
      !w1.allFinite() || !w2.allFinite() || !std::isfinite(gain) || gain < config_.gain_min ||
      gain > config_.gain_max) {
    return false;
  }
  w1_ = w1;
  w2_ = w2;
  gain_ = gain;
  return true;
}

bool AccelerationModel::all_finite() const {
  return w1_.allFinite() && w2_.allFinite() && std::isfinite(gain_);
}

}  // namespace armloop::controller
