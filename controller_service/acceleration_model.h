// The predictive feed-forward variant's model of one joint (docs/method.md, "The predictive
// feed-forward variant"): the paper's affine-in-u form (eqs. 2, 4: Φ + Ψ·u), one level down —
// on the joint's acceleration instead of its next position, where the torque's effect is not
// hidden under q + q̇ dt:
//
//   â(k) = f(x(k)) + g · u(k)          (normalized units: a in accel_scale, u in J·accel_scale)
//
// f: the drift (gravity, coupling to the other joints, what the nominal inertia misses), a
// network of tanh hidden units on x (or, the ablation, linear in x); g: the input gain, the
// nominal inertia over the effective one (1 at the start), learned, projected on [g_min, g_max].
// Trained online by a normalized gradient (NLMS) on e = a − â, with a the measured acceleration.
// Fixed sizes: no allocation anywhere.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/joint_vector.h"

namespace armloop::controller {

inline constexpr int kFeedforwardHidden = 16;  // tanh hidden units of f
// x: bias, the joint's own sin q, cos q, q̇, and per joint of the arm its reference's sin, cos,
// q̇_d, q̈_d.
inline constexpr int kOwnFeatures = 4;
inline constexpr int kFeaturesPerReference = 4;
inline constexpr int kMaxFeatures = kOwnFeatures + kFeaturesPerReference * kMaxJoints;

class AccelerationModel {
 public:
  using Features = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFeatures, 1>;
  using Hidden = Eigen::Matrix<double, kFeedforwardHidden, 1>;
  using HiddenWeights = Eigen::Matrix<double, kFeedforwardHidden, Eigen::Dynamic, Eigen::ColMajor,
                                      kFeedforwardHidden, kMaxFeatures>;
  using OutputWeights = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor,
                                      kFeedforwardHidden + 1 + kMaxFeatures, 1>;

  enum class Drift { kNetwork, kLinear };  // f: tanh network on x, or linear in x (ablation)

  struct Config {
    int features = kOwnFeatures;  // the size of x
    Drift drift = Drift::kNetwork;
    bool learn_hidden = true;  // false: the hidden layer stays at its random start (ablation)
    bool learn_gain = true;    // false: g stays at 1, the nominal inertia (ablation)
    double mu_output = 0.15;   // NLMS step of f's output layer and of g, in (0, 2)
    double mu_hidden = 0.1;    // normalized-gradient step of the hidden layer
    double gain_min = 0.2;     // the projection of g: J_nominal / J_effective in [min, max]
    double gain_max = 5.0;
    double init_weight_scale = 2.0;  // hidden weights ~ U(−s, s) / sqrt(features)
    std::uint64_t seed = 1;
  };

  explicit AccelerationModel(const Config& config);

  // f(x); keeps the hidden activations for learn().
  double drift(const Features& x);
  double gain() const { return gain_; }
  // One NLMS step on the transition x, u → a (normalized units). Discards an update with a
  // non-finite entry and returns false then.
  bool learn(const Features& x, double u, double a);

  const HiddenWeights& hidden_weights() const { return w1_; }
  const OutputWeights& output_weights() const { return w2_; }
  int features() const { return config_.features; }
  // Starts from saved weights (a checkpoint): false, changing nothing, unless the sizes are this
  // model's, every value is finite and g is within [gain_min, gain_max].
  bool restore(const HiddenWeights& w1, const OutputWeights& w2, double gain);

  bool all_finite() const;
  // Checkpoint fields (state_archive.h): the learned weights and gain.
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    a(s.w1_);
    a(s.w2_);
    a(s.gain_);
  }

 private:
  // The output layer's regressor: [tanh(W1 x); 1] (network) or x (linear).
  const OutputWeights& regressor(const Features& x);

  Config config_;
  HiddenWeights w1_;
  OutputWeights w2_;
  double gain_ = 1.0;
  Hidden hidden_ = Hidden::Zero();
  OutputWeights phi_;  // the regressor of the last drift()
};

}  // namespace armloop::controller
