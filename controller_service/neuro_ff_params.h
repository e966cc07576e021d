// Parameters of the predictive feed-forward variant of one joint (neuro_ff.h; docs/method.md,
// "The predictive feed-forward variant"), with armloop's defaults. The paper has no such
// variant: it is the one where the model carries the torque's effect and is used for control.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "controller_service/acceleration_model.h"
#include "controller_service/pid_gains.h"

namespace armloop::controller {

// What the model reads besides its own joint's measured q, q̇: the reference of every joint of
// the arm (known to all: it is in the scenario), or only its own.
enum class FeedforwardInputs { kAllReferences, kOwnReference };

struct NeuroFfParams {
  static constexpr AccelerationModel::Config kModelDefaults{};

  PidGains gains = PidGains::Zero();   // the feedback PID's, eq. 3 (fixed_pid's default gains)
  double nominal_inertia = 10.0;       // J [kg·m²]: g = 1 means this inertia; the torque unit
  double dt = 0.002;                   // [s]
  std::optional<double> torque_limit;  // |u| [N·m]; the PID stops integrating beyond it
  int joint = 0;                       // 0-based: which reference is the joint's own
  int joint_count = 2;

  AccelerationModel::Drift drift = AccelerationModel::Drift::kNetwork;  // option "drift"
  bool learn_hidden = true;  // option "hidden": learned | frozen
  bool learn_gain = true;    // option "input_gain": learned | nominal
  FeedforwardInputs inputs = FeedforwardInputs::kAllReferences;  // option "inputs"
  bool feedforward = true;  // option "feedforward": on | off (the model learns, u is the PID's)
  // option "feedback": fixed (the PID of eq. 3 with `gains`) | adaptive (the normalized neuro-PID
  // from `gains`: its gain adaptation, eq. 16, with its own model, beside the feed-forward).
  bool adaptive_feedback = false;

  // The model's constants; their defaults are AccelerationModel::Config's (one place).
  double mu_output = kModelDefaults.mu_output;  // μ_f: NLMS step of f's output layer and of g
  double mu_hidden = kModelDefaults.mu_hidden;  // μ_h: the hidden layer's step
  double accel_scale = 10.0;                    // one unit of acceleration [rad/s²]
  double qdot_scale = 5.0;                      // one unit of q̇ at the model's input [rad/s]
  double gain_min = kModelDefaults.gain_min;    // g = J_nominal / J_effective is projected on
  double gain_max = kModelDefaults.gain_max;    //   [gain_min, gain_max]
  double init_weight_scale = kModelDefaults.init_weight_scale;  // hidden ~ U(−s, s)/sqrt(inputs)
  std::uint64_t seed = 1;

  // The model's input size for these inputs.
  int features() const;
  // Throws ConfigError naming the first bad field.
  void validate() const;
};

}  // namespace armloop::controller
