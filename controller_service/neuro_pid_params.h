// Parameters of the neuro-adaptive PID of one joint (sections III-V), with the paper's values as
// defaults, and the choices the paper leaves open as named options. Two presets:
//   paper()       the scheme as printed, in SI units, every open choice read literally;
//   normalized()  armloop's working variant (docs/method.md: each change and its ablation).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "controller_service/pid_gains.h"

namespace armloop::controller {

// Sign of the gain update (16). kLiteral: K̇ = +α_u v_δ(S_c)|e*_u| h, as printed — which climbs
// J of eq. 6, since sign(S_c) ≈ sign(e*_u) = sign(∂J/∂u). kDescent: the minus sign of descent.
enum class GainSign { kLiteral, kDescent };
// kAbsolute: K += ΔK in SI units (eq. 16 as printed). kRelative: K = K0 ⊙ (1 + θ), θ updated in
// units of the initial gains and projected onto [theta_min, theta_max].
enum class GainForm { kAbsolute, kRelative };
// Hidden-layer rule. kPaper: eq. 17 (divides by (e_m W2 + η)(1 - f) f). kGradient: the same
// surface, with the back-propagated factor e_m W2 f (1 - f) multiplied in (bounded). kFrozen.
enum class HiddenRule { kPaper, kGradient, kFrozen };
// The one-step-ahead predictor. kNetwork: q̂ = Φ̂ + Ψ̂ (eq. 4). kResidual: q̂ = q + q̇ dt +
// output_scale (Φ̂ + Ψ̂): the networks learn what persistence misses. kPersistence: the network
// removed (q̂ = q + q̇ dt): the ablation that asks whether the model earns its place.
enum class Predictor { kNetwork, kResidual, kPersistence };
// ∂q̂/∂u in eq. 7. kNetwork: eqs. 9-11 on the model. kNominal: ½ dt² / J, the sign and size the
// physics gives (M is positive definite, so ∂q_i(k+1)/∂u_i(k) > 0).
enum class Sensitivity { kNetwork, kNominal };
// When adaptation stops. kPaper: |q_d(k+1) - q̂(k+1)| > stop_model_band or |ε(k)| >
// stop_error_band (section V as printed). kModelError: |e_m(k)| > stop_model_band (the paper's
// stated intent: stop while the model approximates poorly). kBand: |q_d(k+1) - q̂(k+1)| >
// stop_model_band or |e_m(k)| > stop_model_band: the printed rule's first half, which keeps the
// gains still through large transients, without the second (|ε| <= 1 mrad almost never holds).
// kNever.
enum class StopRule { kPaper, kModelError, kBand, kNever };
// What drives u while adaptation is stopped. kFreeze: the PID keeps the gains it has (frozen).
// kFixedGains: the PID switches to the initial gains K0 (and back when adaptation resumes).
enum class Takeover { kFreeze, kFixedGains };

struct NeuroPidParams {
  std::string variant = "paper";
  PidGains initial_gains = PidGains::Zero();  // K0: eq. 3's gains at k = 0 (fixed_pid's gains)
  double nominal_inertia = 10.0;  // J [kg·m²]: scales of the normalized variant, kNominal
  double dt = 0.002;              // [s]
  // |u| limit [N·m] (its joint's: RunBasics::torque_limit_of): no integration while u is beyond it
  // and the error pushes further (anti-windup; the paper has no limit). None: no limit.
  std::optional<double> torque_limit;

  // Section V's constants.
  double lambda_m = 1.0;           // λ_m, eq. 13
  double lambda_u = 1.0;           // λ_u, eq. 13
  double lambda_h = 1.0;           // λ_H, eq. 14
  double alpha_m = 5e-4;           // α_m, eq. 15
  double beta_m = 5e-4;            // β_m, eq. 17
  double alpha_u = 8e-3;           // α_u, eq. 16
  double delta = 1e-2;             // δ, eq. 18
  double eta = 1e-8;               // η, eq. 17
  double rho = 0.0;                // ρ, eq. 12 (the paper gives no value)
  double stop_model_band = 0.01;   // section V: |q_d(k+1) - q̂(k+1)| > 0.01 stops adaptation
  double stop_error_band = 0.001;  // section V: |ε(k)| > 0.001 stops adaptation

  // Open choices (paper() reads them literally).
  GainSign gain_sign = GainSign::kLiteral;
  GainForm gain_form = GainForm::kAbsolute;
  HiddenRule hidden_rule = HiddenRule::kPaper;
  Predictor predictor = Predictor::kNetwork;
  Sensitivity sensitivity = Sensitivity::kNetwork;
  StopRule stop_rule = StopRule::kPaper;
  Takeover takeover = Takeover::kFreeze;
  bool normalized_units = false;  // errors, inputs and gains in the units below instead of SI
  bool surface_per_step = false;  // ė in eqs. 13-14 per step (T = 1) instead of per second (dt)
  double error_scale = 0.01;      // [rad] one unit of tracking error (normalized units)
  double output_scale = 1e-4;     // [rad] one unit of network output (kResidual)
  double qdot_scale = 5.0;        // [rad/s] one unit of q̇ at the network input (normalized)
  double q_scale = 3.14159;       // [rad] one unit of q at the network input (normalized)
  double theta_min = -0.5;        // projection of θ (kRelative): K between 0.5 K0 ...
  double theta_max = 3.0;         // ... and 4 K0
  // Switching σ-modification of the gain adaptation (Ioannou and Kokotovic), each step, per gain
  // s with relative offset θ_s = K_s/K0_s − 1: θ_s −= dt σ_s θ_s, σ_s = 0 while |θ_s| <= M0,
  // rising linearly to σ0 = 1/τ_σ at 2 M0 and σ0 beyond. The learning within M0 is eq. 16's;
  // beyond, what the arm no longer needs is un-learned and the drift is bounded.
  double gain_leak_time_s = 0.0;   // τ_σ [s]; 0: no leakage (the paper's eq. 16)
  double gain_leak_free = 1.0;     // M0: |θ_s| up to this is left alone
  double init_weight_scale = 0.1;  // initial weights ~ U(-s, s)
  std::uint64_t seed = 1;          // initial weights

  static NeuroPidParams paper();
  static NeuroPidParams normalized();

  // Throws ConfigError naming the first bad value.
  void validate() const;
};

// Option names as scenario files spell them ("literal", "descent", ...); throw ConfigError.
GainSign parse_gain_sign(const std::string& s);
GainForm parse_gain_form(const std::string& s);
HiddenRule parse_hidden_rule(const std::string& s);
Predictor parse_predictor(const std::string& s);
Sensitivity parse_sensitivity(const std::string& s);
StopRule parse_stop_rule(const std::string& s);
Takeover parse_takeover(const std::string& s);

}  // namespace armloop::controller
