#include "controller_service/controller_config.h"

#include <cmath>
#include <utility>

#include "common/errors.h"

namespace armloop::controller {
namespace {

namespace pb = ::armloop::scenario;
using contract::FieldCheck;
using contract::finite_positive;

// Which `controller` entry serves each joint: its own, else the joint-0 entry.
struct Entries {
  std::vector<const pb::JointController*> per_joint;
  std::vector<int> index_of;  // the entry's index in the file, for messages
  const pb::JointController* fallback = nullptr;
  int fallback_index = -1;
};

Entries index_entries(const pb::Scenario& s, int n, const FieldCheck& r) {
  Entries e;
  e.per_joint.assign(static_cast<std::size_t>(n), nullptr);
  e.index_of.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < s.controller_size(); ++i) {
    const pb::JointController& c = s.controller(i);
    const std::string p = "controller[" + std::to_string(i) + "]";
    r.check(c.joint() <= static_cast<unsigned>(n), s, "controller", p + ".joint",
            "joint " + std::to_string(c.joint()) + " is not in the " + std::to_string(n) +
                "-joint arm (1.." + std::to_string(n) + ", or 0 for all)",
            i);
    r.check(c.kind_case() != pb::JointController::KIND_NOT_SET, s, "controller", p,
            "no controller kind (fixed_pid, neuro_pid or computed_torque)", i);
    if (c.joint() == 0) {
      r.check(e.fallback == nullptr, s, "controller", p + ".joint", "a second entry for joint 0",
              i);
      e.fallback = &c;
      e.fallback_index = i;
    } else {
      auto& slot = e.per_joint[c.joint() - 1];
      r.check(slot == nullptr, s, "controller", p + ".joint",
              "joint " + std::to_string(c.joint()) + " already has a controller", i);
      slot = &c;
      e.index_of[c.joint() - 1] = i;
    }
  }
  return e;
}

// The neuro-PID's named options and scales (scenario.proto: NeuroPid.option, .scale).
void apply_neuro_options(const pb::NeuroPid& np, NeuroPidParams& q) {
  for (const auto& [key, value] : np.option()) {
    if (key == "gain_sign")
      q.gain_sign = parse_gain_sign(value);
    else if (key == "gain_form")
      q.gain_form = parse_gain_form(value);
    else if (key == "hidden_rule")
      q.hidden_rule = parse_hidden_rule(value);
    else if (key == "predictor")
      q.predictor = parse_predictor(value);
    else if (key == "sensitivity")
      q.sensitivity = parse_sensitivity(value);
    else if (key == "stop_rule")
      q.stop_rule = parse_stop_rule(value);
    else if (key == "takeover")
      q.takeover = parse_takeover(value);
    else if (key == "surface_time") {
      if (value != "second" && value != "step") {
        throw ConfigError("surface_time: unknown option '" + value + "' (one of: second, step)");
      }
      q.surface_per_step = value == "step";
    } else if (key == "units") {
      if (value != "si" && value != "normalized") {
        throw ConfigError("units: unknown option '" + value + "' (one of: si, normalized)");
      }
      q.normalized_units = value == "normalized";
    } else {
      throw ConfigError("unknown option '" + key +
                        "' (gain_sign, gain_form, hidden_rule, predictor, sensitivity, "
                        "stop_rule, takeover, units, surface_time)");
    }
  }
  for (const auto& [key, value] : np.scale()) {
    if (key == "error_scale")
      q.error_scale = value;
    else if (key == "output_scale")
      q.output_scale = value;
    else if (key == "qdot_scale")
      q.qdot_scale = value;
    else if (key == "q_scale")
      q.q_scale = value;
    else if (key == "theta_min")
      q.theta_min = value;
    else if (key == "theta_max")
      q.theta_max = value;
    else {
      throw ConfigError("unknown scale '" + key +
                        "' (error_scale, output_scale, qdot_scale, q_scale, theta_min, "
                        "theta_max)");
    }
  }
}

// Resolves one joint's entry `c` (index `ci` in the file).
class JointResolver {
 public:
  JointResolver(const pb::Scenario& s, const contract::RunBasics& b, const FieldCheck& r, int j,
                int ci)
      : s_(s), b_(b), r_(r), j_(j), ci_(ci), p_("controller[" + std::to_string(ci) + "]") {}

  ControllerSpec resolve(const pb::JointController& c) const {
    ControllerSpec spec;
    switch (c.kind_case()) {
      case pb::JointController::kFixedPid:
        spec.kind = ControllerSpec::Kind::kFixedPid;
        spec.gains = gains_of(c.fixed_pid().gains(), p_ + ".fixed_pid.gains").first;
        break;
      case pb::JointController::kComputedTorque: {
        spec.kind = ControllerSpec::Kind::kComputedTorque;
        const auto& ct = c.computed_torque();
        spec.ct_omega = ct.has_omega_rad_s() ? ct.omega_rad_s() : 20.0;
        spec.ct_nominal_payload = ct.has_nominal_payload_kg() ? ct.nominal_payload_kg() : 0.0;
        r_.check(finite_positive(spec.ct_omega), s_, "controller",
                 p_ + ".computed_torque.omega_rad_s",
                 "must be > 0, got " + FieldCheck::num(spec.ct_omega), ci_);
        r_.check(std::isfinite(spec.ct_nominal_payload) && spec.ct_nominal_payload >= 0.0, s_,
                 "controller", p_ + ".computed_torque.nominal_payload_kg", "must be >= 0 kg", ci_);
        break;
      }
      case pb::JointController::kNeuroPid:
        neuro(c.neuro_pid(), spec);
        break;
      case pb::JointController::KIND_NOT_SET:
        break;
    }
    return spec;
  }

 private:
  // K1..K3 by a triple pole at ω on the nominal inertia (pid_gains.h), each overridable.
  std::pair<PidGains, double> gains_of(const pb::PidGains& g, const std::string& gp) const {
    const double omega = g.has_omega_rad_s() ? g.omega_rad_s() : 20.0;
    const double inertia = g.has_nominal_inertia() ? g.nominal_inertia() : b_.nominal_inertia[j_];
    r_.check(finite_positive(omega), s_, "controller", gp + ".omega_rad_s",
             "must be > 0, got " + FieldCheck::num(omega), ci_);
    r_.check(finite_positive(inertia), s_, "controller", gp + ".nominal_inertia",
             "must be > 0 kg·m², got " + FieldCheck::num(inertia), ci_);
    PidGains k = triple_pole_gains(inertia, omega, b_.dt());
    if (g.has_k1()) k[0] = g.k1();
    if (g.has_k2()) k[1] = g.k2();
    if (g.has_k3()) k[2] = g.k3();
    r_.check(k.allFinite(), s_, "controller", gp, "gains must be finite", ci_);
    return {k, inertia};
  }

  void neuro(const pb::NeuroPid& np, ControllerSpec& spec) const {
    spec.kind = ControllerSpec::Kind::kNeuroPid;
    const std::string variant = np.variant().empty() ? "paper" : np.variant();
    const std::string np_path = p_ + ".neuro_pid";
    if (variant == "paper") {
      spec.neuro = NeuroPidParams::paper();
    } else if (variant == "normalized") {
      spec.neuro = NeuroPidParams::normalized();
    } else {
      r_.fail(s_, "controller", ci_, np_path + ".variant",
              "unknown variant '" + variant + "' (paper or normalized)");
    }
    NeuroPidParams& q = spec.neuro;
    const auto [k0, inertia] = gains_of(np.initial_gains(), np_path + ".initial_gains");
    q.initial_gains = k0;
    spec.gains = k0;
    q.nominal_inertia = inertia;
    q.dt = b_.dt();
    q.seed = b_.seed * 1000003ULL + static_cast<std::uint64_t>(j_ + 1);
    if (np.has_lambda_m()) q.lambda_m = np.lambda_m();
    if (np.has_lambda_u()) q.lambda_u = np.lambda_u();
    if (np.has_lambda_h()) q.lambda_h = np.lambda_h();
    if (np.has_alpha_m()) q.alpha_m = np.alpha_m();
    if (np.has_beta_m()) q.beta_m = np.beta_m();
    if (np.has_alpha_u()) q.alpha_u = np.alpha_u();
    if (np.has_delta()) q.delta = np.delta();
    if (np.has_eta()) q.eta = np.eta();
    if (np.has_rho()) q.rho = np.rho();
    if (np.has_stop_model_band()) q.stop_model_band = np.stop_model_band();
    if (np.has_stop_error_band()) q.stop_error_band = np.stop_error_band();
    if (np.has_init_weight_scale()) q.init_weight_scale = np.init_weight_scale();
    try {
      apply_neuro_options(np, q);
      q.validate();
    } catch (const ConfigError& e) {
      r_.fail(s_, "controller", ci_, np_path, e.what());
    }
    // "{joint}" in a path stands for the joint number, so one entry serves every joint.
    const auto per_joint_path = [this](std::string path) {
      const std::string token = "{joint}";
      for (auto at = path.find(token); at != std::string::npos; at = path.find(token)) {
        path.replace(at, token.size(), std::to_string(j_ + 1));
      }
      return path;
    };
    spec.load_weights = r_.path_of(per_joint_path(np.load_weights()));
    spec.save_weights = per_joint_path(np.save_weights());  // relative to the run directory
  }

  const pb::Scenario& s_;
  const contract::RunBasics& b_;
  const FieldCheck& r_;
  int j_, ci_;
  std::string p_;
};

ControllerSpec resolve_joint(const pb::Scenario& s, const contract::RunBasics& b,
                             const FieldCheck& r, const Entries& e, int j) {
  const pb::JointController* c = e.per_joint[static_cast<std::size_t>(j)];
  int ci = e.index_of[static_cast<std::size_t>(j)];
  if (c == nullptr) {
    c = e.fallback;
    ci = e.fallback_index;
  }
  if (c == nullptr) {
    r.fail(s, "controller", -1, "controller",
           "joint " + std::to_string(j + 1) + " has no controller (add one with joint: " +
               std::to_string(j + 1) + " or joint: 0)");
  }
  return JointResolver(s, b, r, j, ci).resolve(*c);
}

}  // namespace

std::string ControllerSpec::label() const {
  switch (kind) {
    case Kind::kFixedPid:
      return "fixed_pid";
    case Kind::kNeuroPid:
      return "neuro_pid/" + neuro.variant;
    case Kind::kComputedTorque:
      return "computed_torque";
  }
  return "?";
}

ControllerSpec resolve_controller(const contract::ScenarioSource& source,
                                  const contract::RunBasics& basics, int joint) {
  const Entries e = index_entries(source.proto(), basics.joint_count(), source.check());
  return resolve_joint(source.proto(), basics, source.check(), e, joint);
}

std::vector<ControllerSpec> resolve_controllers(const contract::ScenarioSource& source,
                                                const contract::RunBasics& basics) {
  const Entries e = index_entries(source.proto(), basics.joint_count(), source.check());
  std::vector<ControllerSpec> specs;
  for (int j = 0; j < basics.joint_count(); ++j) {
    specs.push_back(resolve_joint(source.proto(), basics, source.check(), e, j));
  }
  return specs;
}

}  // namespace armloop::controller
