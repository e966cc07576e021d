#include "controller_service/neuro_pid_params.h"

#include <cmath>
#include <map>

#include "common/errors.h"

namespace armloop::controller {
namespace {

template <typename E>
E parse_option(const std::string& s, const char* what, const std::map<std::string, E>& names) {
  const auto it = names.find(s);
  if (it != names.end()) return it->second;
  std::string allowed;
  for (const auto& [name, value] : names) allowed += (allowed.empty() ? "" : ", ") + name;
  throw ConfigError(std::string(what) + ": unknown option '" + s + "' (one of: " + allowed + ")");
}

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) {
    throw ConfigError("neuro_pid." + field + ": must be " + rule + ", got " +
                      std::to_string(value));
  }
}

}  // namespace

NeuroPidParams NeuroPidParams::paper() { return NeuroPidParams{}; }

NeuroPidParams NeuroPidParams::normalized() {
  NeuroPidParams p;
  p.variant = "normalized";
  p.gain_sign = GainSign::kDescent;
  p.gain_form = GainForm::kRelative;
  p.hidden_rule = HiddenRule::kGradient;
  p.predictor = Predictor::kResidual;
  p.sensitivity = Sensitivity::kNominal;
  p.stop_rule = StopRule::kBand;
  p.takeover = Takeover::kFreeze;
  p.normalized_units = true;
  p.surface_per_step = true;
  p.alpha_u = 2e-2;  // re-tuned for normalized units (the paper's 8e-3 is ablated in method.md)
  // Un-learning (issue 19): gains beyond 2 K0 (θ > M0 = 1) leak back at up to 1/s. Over 48 s of
  // nominal running K1 then stays near 2.1 K0 instead of reaching the 4 K0 bound; after a 32 kg
  // drop it comes down from 2.8 to 2.1 K0 within 4 s (docs/method.md).
  p.gain_leak_time_s = 1.0;
  p.gain_leak_free = 1.0;
  return p;
}

void NeuroPidParams::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(initial_gains.allFinite(), "initial_gains", "finite", initial_gains.sum());
  require(positive(nominal_inertia), "nominal_inertia", "finite and > 0", nominal_inertia);
  require(positive(dt), "dt", "finite and > 0", dt);
  require(positive(lambda_m), "lambda_m", "finite and > 0 (eq. 13)", lambda_m);
  require(positive(lambda_u), "lambda_u", "finite and > 0 (eq. 13)", lambda_u);
  require(positive(lambda_h), "lambda_h", "finite and > 0 (eq. 14)", lambda_h);
  require(positive(alpha_m), "alpha_m", "finite and > 0 (eq. 15)", alpha_m);
  require(positive(beta_m), "beta_m", "finite and > 0 (eq. 17)", beta_m);
  require(positive(alpha_u), "alpha_u", "finite and > 0 (eq. 16)", alpha_u);
  require(positive(delta), "delta", "finite and > 0 (eq. 18)", delta);
  require(positive(eta), "eta", "finite and > 0 (eq. 17)", eta);
  require(std::isfinite(rho) && rho >= 0.0, "rho", "finite and >= 0 (eq. 12)", rho);
  require(positive(stop_model_band), "stop_model_band", "finite and > 0", stop_model_band);
  require(positive(stop_error_band), "stop_error_band", "finite and > 0", stop_error_band);
  require(positive(error_scale), "error_scale", "finite and > 0", error_scale);
  require(positive(output_scale), "output_scale", "finite and > 0", output_scale);
  require(positive(qdot_scale), "qdot_scale", "finite and > 0", qdot_scale);
  require(positive(q_scale), "q_scale", "finite and > 0", q_scale);
  require(std::isfinite(theta_min) && theta_min > -1.0, "theta_min", "finite and > -1", theta_min);
  require(std::isfinite(theta_max) && theta_max > theta_min, "theta_max", "finite and > theta_min",
          theta_max);
  require(std::isfinite(gain_leak_time_s) && gain_leak_time_s >= 0.0, "gain_leak_time_s",
          "finite and >= 0", gain_leak_time_s);
  require(gain_leak_time_s == 0.0 || gain_leak_time_s >= 10.0 * dt, "gain_leak_time_s",
          "0 (none) or at least 10 dt (a gentle pull, not a reset)", gain_leak_time_s);
  require(positive(gain_leak_free), "gain_leak_free", "finite and > 0", gain_leak_free);
  require(positive(init_weight_scale), "init_weight_scale", "finite and > 0", init_weight_scale);
}

GainSign parse_gain_sign(const std::string& s) {
  return parse_option<GainSign>(s, "gain_sign",
                                {{"literal", GainSign::kLiteral}, {"descent", GainSign::kDescent}});
}
GainForm parse_gain_form(const std::string& s) {
  return parse_option<GainForm>(
      s, "gain_form", {{"absolute", GainForm::kAbsolute}, {"relative", GainForm::kRelative}});
}
HiddenRule parse_hidden_rule(const std::string& s) {
  return parse_option<HiddenRule>(s, "hidden_rule",
                                  {{"paper", HiddenRule::kPaper},
                                   {"gradient", HiddenRule::kGradient},
                                   {"frozen", HiddenRule::kFrozen}});
}
Predictor parse_predictor(const std::string& s) {
  return parse_option<Predictor>(s, "predictor",
                                 {{"network", Predictor::kNetwork},
                                  {"residual", Predictor::kResidual},
                                  {"persistence", Predictor::kPersistence}});
}
Sensitivity parse_sensitivity(const std::string& s) {
  return parse_option<Sensitivity>(
      s, "sensitivity", {{"network", Sensitivity::kNetwork}, {"nominal", Sensitivity::kNominal}});
}
StopRule parse_stop_rule(const std::string& s) {
  return parse_option<StopRule>(s, "stop_rule",
                                {{"paper", StopRule::kPaper},
                                 {"model_error", StopRule::kModelError},
                                 {"band", StopRule::kBand},
                                 {"never", StopRule::kNever}});
}
Takeover parse_takeover(const std::string& s) {
  return parse_option<Takeover>(
      s, "takeover", {{"freeze", Takeover::kFreeze}, {"fixed_gains", Takeover::kFixedGains}});
}

}  // namespace armloop::controller
