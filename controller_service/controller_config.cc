#include "controller_service/controller_config.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>

#include "common/errors.h"
#include "controller_service/controller_params.h"

namespace armloop::controller {
namespace {

namespace pb = ::armloop::scenario;
using contract::FieldCheck;
using contract::ParamReader;
using contract::ParamSpec;

// The parameters this file reads (controller_params.h).
const ParamSpec& kOmega = params::kPidGains["omega_rad_s"];
const ParamSpec& kDesignInertia = params::kPidGains["design_inertia"];
const ParamSpec& kInertia = params::kPidGains["nominal_inertia"];
const ParamSpec* const kGain[3] = {&params::kPidGains["k1"], &params::kPidGains["k2"],
                                   &params::kPidGains["k3"]};
const ParamSpec& kCtOmega = params::kComputedTorque["omega_rad_s"];
const ParamSpec& kCtPayload = params::kComputedTorque["nominal_payload_kg"];
const ParamSpec& kVariant = params::kNeuroPid["variant"];
const ParamSpec& kLoadWeights = params::kNeuroPid["load_weights"];
const ParamSpec& kSaveWeights = params::kNeuroPid["save_weights"];
const ParamSpec& kFfLoadWeights = params::kNeuroFf["load_weights"];
const ParamSpec& kFfSaveWeights = params::kNeuroFf["save_weights"];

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
            "no controller kind (fixed_pid, neuro_pid, neuro_ff or computed_torque)", i);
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

// "gain_sign, gain_form, ...": a key table's keys, for messages.
std::string keys_of(const contract::ParamTable& table) {
  std::string keys;
  for (const ParamSpec& s : table) keys += (keys.empty() ? "" : ", ") + std::string(s.field);
  return keys;
}

// The neuro-PID's named options and scales (scenario.proto: NeuroPid.option, .scale; the keys in
// controller_params.h).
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
      throw ConfigError("unknown option '" + key + "' (" + keys_of(params::kNeuroPidOption) + ")");
    }
  }
  for (const auto& [key, value] : np.scale()) {
    const auto* scale =
        std::find_if(std::begin(params::kNeuroScales), std::end(params::kNeuroScales),
                     [&](const auto& s) { return key == s.spec.field; });
    if (scale == std::end(params::kNeuroScales)) {
      throw ConfigError("unknown scale '" + key + "' (" + keys_of(params::kNeuroPidScale) + ")");
    }
    q.*scale->member = value;
  }
}

// neuro_ff's ablations (scenario.proto: NeuroFf.option; the keys in controller_params.h).
void apply_ff_options(const pb::NeuroFf& m, NeuroFfParams& q) {
  const auto pick = [](const std::string& key, const std::string& value, const char* yes,
                       const char* no) {
    if (value != yes && value != no) {
      throw ConfigError(key + ": unknown option '" + value + "' (one of: " + yes + ", " + no + ")");
    }
    return value == yes;
  };
  for (const auto& [key, value] : m.option()) {
    if (key == "drift") {
      q.drift = pick(key, value, "network", "linear") ? AccelerationModel::Drift::kNetwork
                                                      : AccelerationModel::Drift::kLinear;
    } else if (key == "hidden") {
      q.learn_hidden = pick(key, value, "learned", "frozen");
    } else if (key == "input_gain") {
      q.learn_gain = pick(key, value, "learned", "nominal");
    } else if (key == "inputs") {
      q.inputs = pick(key, value, "all", "own") ? FeedforwardInputs::kAllReferences
                                                : FeedforwardInputs::kOwnReference;
    } else if (key == "feedforward") {
      q.feedforward = pick(key, value, "on", "off");
    } else if (key == "feedback") {
      q.adaptive_feedback = !pick(key, value, "fixed", "adaptive");
    } else {
      throw ConfigError("unknown option '" + key + "' (" + keys_of(params::kNeuroFfOption) + ")");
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
    spec.torque_limit = b_.torque_limit_of(j_);
    spec.entry = ci_;
    switch (c.kind_case()) {
      case pb::JointController::kFixedPid:
        spec.kind = ControllerSpec::Kind::kFixedPid;
        spec.gains = gains_of(c.fixed_pid().gains(), p_ + ".fixed_pid.gains", spec).first;
        break;
      case pb::JointController::kComputedTorque: {
        spec.kind = ControllerSpec::Kind::kComputedTorque;
        const ParamReader ct = reader(c.computed_torque(), p_ + ".computed_torque");
        spec.ct_omega = ct.read<double>(kCtOmega);
        spec.ct_nominal_payload = ct.read<double>(kCtPayload);
        break;
      }
      case pb::JointController::kNeuroPid:
        neuro(c.neuro_pid(), spec);
        break;
      case pb::JointController::kNeuroFf:
        neuro_ff(c.neuro_ff(), spec);
        break;
      case pb::JointController::KIND_NOT_SET:
        break;
    }
    return spec;
  }

 private:
  // The parameters of `m` at `path`; one the file leaves unset is named at the entry's line.
  ParamReader reader(const google::protobuf::Message& m, const std::string& path) const {
    ParamReader rd(r_, m, path, {std::numeric_limits<double>::quiet_NaN(), b_.joint_count()});
    rd.in_element(s_, "controller", ci_);
    return rd;
  }

  // K1..K3 by a triple pole at ω on the nominal inertia (pid_gains.h), each overridable.
  // The design goes into spec.design.
  std::pair<PidGains, double> gains_of(const pb::PidGains& g, const std::string& gp,
                                       ControllerSpec& spec) const {
    const ParamReader rd = reader(g, gp);
    const double omega = rd.read<double>(kOmega);
    const std::string from = rd.read<std::string>(kDesignInertia);
    if (from != "start" && from != "heaviest") {
      rd.fail(kDesignInertia, "unknown value '" + from + "' (start or heaviest)");
    }
    const double inertia = rd.get<double>(kInertia).value_or(
        from == "heaviest" ? b_.heaviest_inertia[j_] : b_.nominal_inertia[j_]);
    rd.check(kInertia, inertia);  // the file's, or the computed default
    PidGains k = triple_pole_gains(inertia, omega, b_.dt());
    spec.design = {inertia, omega, false};
    for (int i = 0; i < 3; ++i) {
      if (const auto ki = rd.read_optional<double>(*kGain[i])) {
        k[i] = *ki;
        spec.design.overridden = true;
      }
    }
    r_.check(k.allFinite(), s_, "controller", gp, "gains must be finite", ci_);
    return {k, inertia};
  }

  void neuro(const pb::NeuroPid& np, ControllerSpec& spec) const {
    spec.kind = ControllerSpec::Kind::kNeuroPid;
    const std::string np_path = p_ + ".neuro_pid";
    const ParamReader rd = reader(np, np_path);
    const std::string variant = rd.read<std::string>(kVariant);
    if (variant == "paper") {
      spec.neuro = NeuroPidParams::paper();
    } else if (variant == "normalized") {
      spec.neuro = NeuroPidParams::normalized();
    } else {
      rd.fail(kVariant, "unknown variant '" + variant + "' (paper or normalized)");
    }
    NeuroPidParams& q = spec.neuro;
    const auto [k0, inertia] = gains_of(np.initial_gains(), np_path + ".initial_gains", spec);
    q.initial_gains = k0;
    spec.gains = k0;
    q.nominal_inertia = inertia;
    q.dt = b_.dt();
    q.torque_limit = b_.torque_limit_of(j_);
    q.seed = b_.seed * 1000003ULL + static_cast<std::uint64_t>(j_ + 1);
    // The learning constants the file sets replace the variant's preset.
    for (const auto& c : params::kNeuroConstants) {
      if (const auto v = rd.get<double>(c.spec)) q.*c.member = *v;
    }
    try {
      apply_neuro_options(np, q);
      q.validate();
    } catch (const ConfigError& e) {
      r_.fail(s_, "controller", ci_, np_path, e.what());
    }
    // validate() checks the table's bounds first, with its own words (tests pin them); the
    // tables' check of what the file set stays, should the two ever part.
    for (const auto& c : params::kNeuroConstants) {
      if (rd.has(c.spec)) rd.check(c.spec, q.*c.member);
    }
    weights_paths(rd, np, np_path, kLoadWeights, kSaveWeights, spec);
  }

  // The checkpoint paths of `m` (its fields `load` and `save`) into spec. "{joint}" in a path
  // stands for the joint number, so one entry serves every joint.
  void weights_paths(const ParamReader& rd, const google::protobuf::Message& m,
                     const std::string& path, const ParamSpec& load, const ParamSpec& save,
                     ControllerSpec& spec) const {
    const auto per_joint_path = [this](std::string p) {
      const std::string token = "{joint}";
      for (auto at = p.find(token); at != std::string::npos; at = p.find(token)) {
        p.replace(at, token.size(), std::to_string(j_ + 1));
      }
      return p;
    };
    spec.load_weights = r_.path_of(per_joint_path(rd.get<std::string>(load).value_or("")));
    if (!spec.load_weights.empty()) {
      spec.load_weights_at = r_.at(m, load.field, -1, path + "." + load.field);
    }
    // Relative to the run directory.
    spec.save_weights = per_joint_path(rd.get<std::string>(save).value_or(""));
  }

  void neuro_ff(const pb::NeuroFf& m, ControllerSpec& spec) const {
    spec.kind = ControllerSpec::Kind::kNeuroFf;
    const std::string path = p_ + ".neuro_ff";
    const ParamReader rd = reader(m, path);
    NeuroFfParams& q = spec.ff;
    const auto [k, inertia] = gains_of(m.gains(), path + ".gains", spec);
    q.gains = spec.gains = k;
    q.nominal_inertia = inertia;
    q.dt = b_.dt();
    q.torque_limit = b_.torque_limit_of(j_);
    q.joint = j_;
    q.joint_count = b_.joint_count();
    q.seed = b_.seed * 1000003ULL + static_cast<std::uint64_t>(j_ + 1);
    for (const auto& c : params::kNeuroFfNumbers) q.*c.member = rd.read<double>(c.spec);
    try {
      apply_ff_options(m, q);
      q.validate();
    } catch (const ConfigError& e) {
      r_.fail(s_, "controller", ci_, path, e.what());
    }
    weights_paths(rd, m, path, kFfLoadWeights, kFfSaveWeights, spec);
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
    case Kind::kNeuroFf:
      return ff.adaptive_feedback ? "neuro_ff/adaptive" : "neuro_ff";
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
