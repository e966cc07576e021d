// The two-layer feed-forward network of eq. (8): P inputs, S log-sigmoid hidden units, one linear
// output. y = Σ_l W2_l f(Σ_r W1_lr A_r). Fixed sizes: no allocation anywhere.
#pragma once

#include <Eigen/Core>
#include <random>

#include "controller_service/sliding_mode.h"

namespace armloop::controller {

template <int P, int S>
struct TwoLayerNetwork {
  using Input = Eigen::Matrix<double, P, 1>;
  using Hidden = Eigen::Matrix<double, S, 1>;
  using HiddenWeights = Eigen::Matrix<double, S, P>;

  static constexpr int kInputs = P;
  static constexpr int kHidden = S;

  HiddenWeights w1 = HiddenWeights::Zero();  // W1_lr: hidden unit l, input r
  Hidden w2 = Hidden::Zero();                // W2_l: output weights

  // Forward pass; `f` receives the hidden activations f_l (kept for the learning rules).
  double forward(const Input& a, Hidden& f) const {
    f = (w1 * a).unaryExpr([](double x) { return log_sigmoid(x); });
    return w2.dot(f);
  }

  // ∂y/∂A_r = Σ_l W2_l f_l (1 - f_l) W1_lr  (eqs. 10, 11), given the activations of `forward`.
  double input_derivative(const Hidden& f, int r) const {
    return (w2.array() * f.array() * (1.0 - f.array()) * w1.col(r).array()).sum();
  }

  // Uniform initial weights in [-scale, scale].
  template <typename Rng>
  void randomize(Rng& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    w1 = w1.unaryExpr([&](double) { return u(rng); });
    w2 = w2.unaryExpr([&](double) { return u(rng); });
  }

  bool all_finite() const { return w1.allFinite() && w2.allFinite(); }
};

}  // namespace armloop::controller
