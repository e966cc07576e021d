// A joint controller's scenario parameters: what controller_config.cc reads (the fixed PID's
// gains, the neuro-PID's learning constants, options and scales, computed torque's poles), one
// table per scenario message (run_contract/param_table.h). docs/scenario-parameters.md is
// generated from them.
//
// The neuro-PID's constants, options and scales default to the variant's preset
// (NeuroPidParams::paper(), ::normalized()); the tables give the presets' values for the docs, and
// tests/run_contract/param_table_test.cc holds them equal, and their bounds equal to
// NeuroPidParams::validate()'s.
#pragma once

#include "controller_service/neuro_ff_params.h"
#include "controller_service/neuro_pid_params.h"
#include "run_contract/param_table.h"

namespace armloop::controller::params {

using contract::computed;
using contract::dflt;
using contract::dflt_str;
using contract::ge;
using contract::gt;
using contract::kJoints;
using contract::kNoBound;
using contract::le;
using contract::lt;
using contract::none;
using contract::ParamSpec;
using contract::ParamTable;
using contract::preset;
using contract::preset_str;
using PT = contract::ParamType;

inline constexpr ParamSpec kJointControllerSpecs[] = {
    {"joint", PT::kUInt32, dflt(0, "0: every joint without its own entry"), kNoBound, le(kJoints),
     "", "the joint this entry controls", "", "",
     "at most one entry per joint and one with joint 0"},
};
inline constexpr ParamTable kJointController =
    contract::param_table("armloop.scenario.JointController",
                          "controller_service/controller_config.cc", kJointControllerSpecs);

inline constexpr ParamSpec kPidGainsSpecs[] = {
    {"omega_rad_s", PT::kDouble, dflt(20), gt(0), kNoBound, "rad/s",
     "the triple pole of the gains' pole placement on J", "ω"},
    {"nominal_inertia", PT::kDouble,
     computed("(10, 2) kg·m² on the paper's arm, else M_jj(q_d(0)): joint j's inertia at the "
              "start pose, the other joints held"),
     gt(0), kNoBound, "kg·m²", "the inertia the gains (and the brakes) are designed on", "J"},
    {"k1", PT::kDouble, computed("−3 J ω²"), kNoBound, kNoBound, "N·m/rad",
     "K1, on ε(k) = q − q_d: overrides the pole placement", "K1", "eq. 3"},
    {"k2", PT::kDouble, computed("−J ω³ dt"), kNoBound, kNoBound, "N·m/rad",
     "K2, on Σ ε(l): overrides the pole placement", "K2", "eq. 3"},
    {"k3", PT::kDouble, computed("−3 J ω / dt"), kNoBound, kNoBound, "N·m/rad",
     "K3, on ε(k) − ε(k−1): overrides the pole placement", "K3", "eq. 3"},
    {"design_inertia", PT::kString, dflt_str("start"), kNoBound, kNoBound, "",
     "the J of the pole placement when nominal_inertia is not set: start, the default above; "
     "heaviest, the largest M_jj along the reference over the scenario's payloads (no pose or "
     "payload then makes the joint heavier than its gains assume: Routh's bound, docs/method.md)",
     "", "", "start or heaviest"},
};
inline constexpr ParamTable kPidGains = contract::param_table(
    "armloop.scenario.PidGains", "controller_service/controller_config.cc", kPidGainsSpecs);

inline constexpr ParamSpec kNeuroPidSpecs[] = {
    {"variant", PT::kString, dflt_str("paper"), kNoBound, kNoBound, "",
     "the preset of the defaults below and of the options (docs/method.md): the scheme as "
     "printed, or armloop's working one",
     "", "", "paper or normalized"},
    {"lambda_m", PT::kDouble, preset(1), gt(0), kNoBound, "",
     "λ of the model's sliding surface S_m = ė_m + λ_m e_m", "λ_m", "eq. 13"},
    {"lambda_u", PT::kDouble, preset(1), gt(0), kNoBound, "",
     "λ of the controller's sliding surface S_c", "λ_u", "eq. 13"},
    {"lambda_h", PT::kDouble, preset(1), gt(0), kNoBound, "",
     "λ of the hidden layers' sliding surface S_H", "λ_H", "eq. 14"},
    {"alpha_m", PT::kDouble, preset(5e-4), gt(0), kNoBound, "",
     "learning rate of the networks' output layers", "α_m", "eq. 15"},
    {"beta_m", PT::kDouble, preset(5e-4), gt(0), kNoBound, "",
     "learning rate of the networks' hidden layers", "β_m", "eq. 17"},
    {"alpha_u", PT::kDouble, preset(8e-3, "0.02 (normalized)"), gt(0), kNoBound, "",
     "learning rate of the PID gains", "α_u", "eq. 16"},
    {"delta", PT::kDouble, preset(1e-2), gt(0), kNoBound, "",
     "boundary layer of v_δ(S) = S / (|S| + δ)", "δ", "eq. 18"},
    {"eta", PT::kDouble, preset(1e-8), gt(0), kNoBound, "",
     "keeps eq. 17's divisor (e_m W2 + η) off zero", "η", "eq. 17"},
    {"rho", PT::kDouble, preset(0), ge(0), kNoBound, "",
     "torque penalty: e*_u = e_u + ρ u (the paper gives no value)", "ρ", "eq. 12"},
    {"stop_model_band", PT::kDouble, preset(0.01), gt(0), kNoBound, "rad",
     "adaptation stops while |q_d(k+1) − q̂(k+1)| is above it", "", "§V"},
    {"stop_error_band", PT::kDouble, preset(0.001), gt(0), kNoBound, "rad",
     "adaptation stops while |ε(k)| is above it (stop_rule paper)", "", "§V"},
    {"init_weight_scale", PT::kDouble, preset(0.1), gt(0), kNoBound, "",
     "initial weights ~ U(−s, s), seeded per joint", "s"},
    {"load_weights", PT::kString, none("random initial weights"), kNoBound, kNoBound, "",
     "start from these weights: a path relative to the scenario file, {joint} the joint number"},
    {"save_weights", PT::kString, none("not saved"), kNoBound, kNoBound, "",
     "write the learned weights here: relative to the run directory, {joint} the joint number"},
};
inline constexpr ParamTable kNeuroPid = contract::param_table(
    "armloop.scenario.NeuroPid", "controller_service/controller_config.cc", kNeuroPidSpecs);

// NeuroPid.option: the choices the paper leaves open (docs/method.md), by name.
inline constexpr ParamSpec kNeuroPidOptionSpecs[] = {
    {"gain_sign", PT::kString, preset_str("literal (paper), descent (normalized)"), kNoBound,
     kNoBound, "", "sign of the gain update: as printed (+, climbs J) or descent (−)", "", "eq. 16",
     "literal or descent"},
    {"gain_form", PT::kString, preset_str("absolute (paper), relative (normalized)"), kNoBound,
     kNoBound, "", "K += ΔK in SI units, or K = K0 (1 + θ), θ projected on [theta_min, theta_max]",
     "", "eq. 16", "absolute or relative"},
    {"hidden_rule", PT::kString, preset_str("paper (paper), gradient (normalized)"), kNoBound,
     kNoBound, "", "the hidden layers' rule: eq. 17 as printed, its bounded gradient, or frozen",
     "", "eq. 17", "paper, gradient or frozen"},
    {"predictor", PT::kString, preset_str("network (paper), residual (normalized)"), kNoBound,
     kNoBound, "", "q̂ = Φ̂ + Ψ̂; q + q̇ dt + output_scale (Φ̂ + Ψ̂); or q + q̇ dt (the network removed)",
     "", "eq. 4", "network, residual or persistence"},
    {"sensitivity", PT::kString, preset_str("network (paper), nominal (normalized)"), kNoBound,
     kNoBound, "", "∂q̂/∂u: the network's, or the physics' ½ dt² / J", "", "eq. 7",
     "network or nominal"},
    {"stop_rule", PT::kString, preset_str("paper (paper), band (normalized)"), kNoBound, kNoBound,
     "", "when adaptation stops (neuro_pid_params.h: StopRule)", "", "§V",
     "paper, model_error, band or never"},
    {"takeover", PT::kString, preset_str("freeze (both)"), kNoBound, kNoBound, "",
     "what drives u while adaptation is stopped: the frozen gains, or K0", "", "",
     "freeze or fixed_gains"},
    {"units", PT::kString, preset_str("si (paper), normalized (normalized)"), kNoBound, kNoBound,
     "", "errors, inputs and gains in SI, or in the scales' units", "", "", "si or normalized"},
    {"surface_time", PT::kString, preset_str("second (paper), step (normalized)"), kNoBound,
     kNoBound, "", "ė in eqs. 13-14 per second (dt) or per step (T = 1)", "", "eqs. 13-14",
     "second or step"},
};
inline constexpr ParamTable kNeuroPidOption =
    contract::map_key_table("armloop.scenario.NeuroPid", "option",
                            "controller_service/controller_config.cc", kNeuroPidOptionSpecs);

// NeuroPid.scale: the scales of the normalized units and of the relative gains, by name.
inline constexpr ParamSpec kNeuroPidScaleSpecs[] = {
    {"error_scale", PT::kDouble, preset(0.01), gt(0), kNoBound, "rad",
     "one unit of tracking error (units normalized)"},
    {"output_scale", PT::kDouble, preset(1e-4), gt(0), kNoBound, "rad",
     "one unit of network output (predictor residual)"},
    {"qdot_scale", PT::kDouble, preset(5), gt(0), kNoBound, "rad/s",
     "one unit of q̇ at the networks' input (units normalized)"},
    {"q_scale", PT::kDouble, preset(3.14159), gt(0), kNoBound, "rad",
     "one unit of q at the networks' input (units normalized)"},
    {"theta_min", PT::kDouble, preset(-0.5), gt(-1), kNoBound, "",
     "gain_form relative: K >= (1 + theta_min) K0", "θ_min"},
    {"theta_max", PT::kDouble, preset(3), kNoBound, kNoBound, "",
     "gain_form relative: K <= (1 + theta_max) K0", "θ_max", "", "> theta_min"},
    {"gain_leak_time_s", PT::kDouble, preset(0, "1"), ge(0), kNoBound, "s",
     "switching σ-modification: a gain whose offset |K/K0 − 1| is beyond gain_leak_free is "
     "pulled back toward K0 at up to 1/gain_leak_time_s (un-learning, bounded drift); 0: none",
     "τ_σ", "", "0, or at least 10 dt"},
    {"gain_leak_free", PT::kDouble, preset(1), gt(0), kNoBound, "",
     "the offset |K/K0 − 1| within which the leakage leaves a gain alone", "M_0"},
};
inline constexpr ParamTable kNeuroPidScale =
    contract::map_key_table("armloop.scenario.NeuroPid", "scale",
                            "controller_service/controller_config.cc", kNeuroPidScaleSpecs);

// Where each of the neuro-PID's numbers goes in NeuroPidParams.
struct NeuroNumber {
  const ParamSpec& spec;
  double NeuroPidParams::*member;
};
inline const NeuroNumber kNeuroConstants[] = {
    {kNeuroPid["lambda_m"], &NeuroPidParams::lambda_m},
    {kNeuroPid["lambda_u"], &NeuroPidParams::lambda_u},
    {kNeuroPid["lambda_h"], &NeuroPidParams::lambda_h},
    {kNeuroPid["alpha_m"], &NeuroPidParams::alpha_m},
    {kNeuroPid["beta_m"], &NeuroPidParams::beta_m},
    {kNeuroPid["alpha_u"], &NeuroPidParams::alpha_u},
    {kNeuroPid["delta"], &NeuroPidParams::delta},
    {kNeuroPid["eta"], &NeuroPidParams::eta},
    {kNeuroPid["rho"], &NeuroPidParams::rho},
    {kNeuroPid["stop_model_band"], &NeuroPidParams::stop_model_band},
    {kNeuroPid["stop_error_band"], &NeuroPidParams::stop_error_band},
    {kNeuroPid["init_weight_scale"], &NeuroPidParams::init_weight_scale},
};
inline const NeuroNumber kNeuroScales[] = {
    {kNeuroPidScale["error_scale"], &NeuroPidParams::error_scale},
    {kNeuroPidScale["output_scale"], &NeuroPidParams::output_scale},
    {kNeuroPidScale["qdot_scale"], &NeuroPidParams::qdot_scale},
    {kNeuroPidScale["q_scale"], &NeuroPidParams::q_scale},
    {kNeuroPidScale["theta_min"], &NeuroPidParams::theta_min},
    {kNeuroPidScale["theta_max"], &NeuroPidParams::theta_max},
    {kNeuroPidScale["gain_leak_time_s"], &NeuroPidParams::gain_leak_time_s},
    {kNeuroPidScale["gain_leak_free"], &NeuroPidParams::gain_leak_free},
};

// The predictive feed-forward variant (neuro_ff_params.h; defaults equal NeuroFfParams{}'s,
// tests/run_contract/param_table_test.cc holds them so).
inline constexpr ParamSpec kNeuroFfSpecs[] = {
    {"mu_output", PT::kDouble, dflt(0.15), gt(0), lt(2), "",
     "NLMS step of the model's output layer and input gain", "μ_f"},
    {"mu_hidden", PT::kDouble, dflt(0.1), ge(0), kNoBound, "",
     "normalized-gradient step of the model's hidden layer", "μ_h"},
    {"accel_scale", PT::kDouble, dflt(10), gt(0), kNoBound, "rad/s²",
     "one unit of acceleration (and J · accel_scale one unit of torque)"},
    {"qdot_scale", PT::kDouble, dflt(5), gt(0), kNoBound, "rad/s", "one unit of q̇ at the input"},
    {"gain_min", PT::kDouble, dflt(0.2), gt(0), le(1), "",
     "least input gain g = J_nominal / J_effective (projection)", "g_min"},
    {"gain_max", PT::kDouble, dflt(5), ge(1), kNoBound, "",
     "largest input gain g = J_nominal / J_effective (projection)", "g_max"},
    {"init_weight_scale", PT::kDouble, dflt(2), gt(0), kNoBound, "",
     "hidden weights ~ U(−s, s) / sqrt(inputs), seeded per joint", "s"},
    {"load_weights", PT::kString, none("the random start (f = 0, g = 1)"), kNoBound, kNoBound, "",
     "start from this model: a path relative to the scenario file, {joint} the joint number"},
    {"save_weights", PT::kString, none("not saved"), kNoBound, kNoBound, "",
     "write the learned model here: relative to the run directory, {joint} the joint number"},
};
inline constexpr ParamTable kNeuroFf = contract::param_table(
    "armloop.scenario.NeuroFf", "controller_service/controller_config.cc", kNeuroFfSpecs);

// NeuroFf.option: the ablations, by name.
inline constexpr ParamSpec kNeuroFfOptionSpecs[] = {
    {"drift", PT::kString, dflt_str("network"), kNoBound, kNoBound, "",
     "f, the drift: a tanh network on the inputs, or linear in them", "", "", "network or linear"},
    {"hidden", PT::kString, dflt_str("learned"), kNoBound, kNoBound, "",
     "the network's hidden layer learned, or frozen at its random start", "", "",
     "learned or frozen"},
    {"input_gain", PT::kString, dflt_str("learned"), kNoBound, kNoBound, "",
     "g learned, or held at 1 (the nominal inertia)", "", "", "learned or nominal"},
    {"inputs", PT::kString, dflt_str("all"), kNoBound, kNoBound, "",
     "the references of every joint at the model's input, or only its own", "", "", "all or own"},
    {"feedforward", PT::kString, dflt_str("on"), kNoBound, kNoBound, "",
     "the model's torque added to the PID's, or not (the model still learns)", "", "", "on or off"},
    {"feedback", PT::kString, dflt_str("fixed"), kNoBound, kNoBound, "",
     "the PID of eq. 3 with fixed gains, or the normalized neuro-PID adapting them (eq. 16)", "",
     "eq. 16", "fixed or adaptive"},
};
inline constexpr ParamTable kNeuroFfOption =
    contract::map_key_table("armloop.scenario.NeuroFf", "option",
                            "controller_service/controller_config.cc", kNeuroFfOptionSpecs);

// Where each of neuro_ff's numbers goes in NeuroFfParams.
struct FfNumber {
  const ParamSpec& spec;
  double NeuroFfParams::*member;
};
inline const FfNumber kNeuroFfNumbers[] = {
    {kNeuroFf["mu_output"], &NeuroFfParams::mu_output},
    {kNeuroFf["mu_hidden"], &NeuroFfParams::mu_hidden},
    {kNeuroFf["accel_scale"], &NeuroFfParams::accel_scale},
    {kNeuroFf["qdot_scale"], &NeuroFfParams::qdot_scale},
    {kNeuroFf["gain_min"], &NeuroFfParams::gain_min},
    {kNeuroFf["gain_max"], &NeuroFfParams::gain_max},
    {kNeuroFf["init_weight_scale"], &NeuroFfParams::init_weight_scale},
};

inline constexpr ParamSpec kComputedTorqueSpecs[] = {
    {"omega_rad_s", PT::kDouble, dflt(20), gt(0), kNoBound, "rad/s",
     "the closed-loop poles: Kp = ω², Kd = 2ω", "ω"},
    {"nominal_payload_kg", PT::kDouble, dflt(0), ge(0), kNoBound, "kg",
     "the payload the model assumes"},
};
inline constexpr ParamTable kComputedTorque =
    contract::param_table("armloop.scenario.ComputedTorque",
                          "controller_service/controller_config.cc", kComputedTorqueSpecs);

}  // namespace armloop::controller::params
