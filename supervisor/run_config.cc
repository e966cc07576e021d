#include "supervisor/run_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/errors.h"
#include "controller_service/pid_gains.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::supervisor {
namespace {

namespace pb = ::armloop::scenario;
using controller::NeuroPidParams;

class Resolver {
 public:
  Resolver(const Locator& where, std::string base_dir)
      : where_(where), base_(std::move(base_dir)) {}

  [[noreturn]] void fail(const google::protobuf::Message& parent, const std::string& field,
                         int index, const std::string& path, const std::string& reason) const {
    throw ConfigError(where_(parent, field, index, path) + ": " + path + ": " + reason);
  }
  void check(bool ok, const google::protobuf::Message& parent, const std::string& field,
             const std::string& path, const std::string& reason, int index = -1) const {
    if (!ok) fail(parent, field, index, path, reason);
  }
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  std::string path_of(const std::string& p) const {
    if (p.empty()) return p;
    const std::filesystem::path fp(p);
    return fp.is_absolute() ? p : (std::filesystem::path(base_) / fp).lexically_normal().string();
  }

 private:
  const Locator& where_;
  std::string base_;
};

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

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

std::string RunConfig::controller_label() const {
  std::string label;
  for (const auto& c : controllers) {
    const std::string l = c.label();
    if (label.find(l) == std::string::npos) label += (label.empty() ? "" : ",") + l;
  }
  return label;
}

RunConfig resolve_scenario(const pb::Scenario& s, const std::string& base_dir,
                           const Locator& where) {
  const Resolver r(where, base_dir);
  RunConfig cfg;
  cfg.name = s.name();
  cfg.description = s.description();
  r.check(!s.name().empty(), s, "name", "name", "required (the run's name)");

  // --- arm ---------------------------------------------------------------------------------
  const pb::Arm& arm = s.arm();
  const bool paper_arm = arm.links_size() == 0;
  if (!paper_arm) {
    cfg.arm.link_lengths.clear();
    cfg.arm.link_masses.clear();
    cfg.arm.viscous_friction.clear();
    bool friction = false;
    for (int i = 0; i < arm.links_size(); ++i) {
      const pb::Link& l = arm.links(i);
      const std::string p = "arm.links[" + std::to_string(i) + "]";
      r.check(finite_positive(l.length_m()), arm, "links", p + ".length_m",
              "must be > 0 m, got " + Resolver::num(l.length_m()), i);
      r.check(finite_positive(l.mass_kg()), arm, "links", p + ".mass_kg",
              "must be > 0 kg, got " + Resolver::num(l.mass_kg()), i);
      r.check(std::isfinite(l.viscous_friction()) && l.viscous_friction() >= 0.0, arm, "links",
              p + ".viscous_friction", "must be >= 0, got " + Resolver::num(l.viscous_friction()),
              i);
      cfg.arm.link_lengths.push_back(l.length_m());
      cfg.arm.link_masses.push_back(l.mass_kg());
      cfg.arm.viscous_friction.push_back(l.viscous_friction());
      friction = friction || l.viscous_friction() > 0.0;
    }
    if (!friction) cfg.arm.viscous_friction.clear();
    r.check(arm.links_size() <= kMaxJoints, arm, "links", "arm.links",
            "at most " + std::to_string(kMaxJoints) + " links, got " +
                std::to_string(arm.links_size()));
  }
  if (arm.payload_link() != 0) {
    r.check(arm.payload_link() <= static_cast<unsigned>(cfg.arm.joint_count()), arm, "payload_link",
            "arm.payload_link",
            "must be 0 (the last link) or 1.." + std::to_string(cfg.arm.joint_count()) + ", got " +
                std::to_string(arm.payload_link()));
    cfg.arm.payload_link = static_cast<int>(arm.payload_link());
  }
  if (arm.has_gravity()) {
    r.check(std::isfinite(arm.gravity()) && arm.gravity() >= 0.0, arm, "gravity", "arm.gravity",
            "must be >= 0 m/s², got " + Resolver::num(arm.gravity()));
    cfg.arm.gravity = arm.gravity();
  }
  if (arm.has_dt()) {
    r.check(finite_positive(arm.dt()) && arm.dt() <= 0.1, arm, "dt", "arm.dt",
            "must be in (0, 0.1] s, got " + Resolver::num(arm.dt()));
    cfg.arm.dt = arm.dt();
  }
  r.check(std::isfinite(arm.initial_payload_kg()) && arm.initial_payload_kg() >= 0.0, arm,
          "initial_payload_kg", "arm.initial_payload_kg",
          "must be >= 0 kg, got " + Resolver::num(arm.initial_payload_kg()));
  cfg.initial_payload_kg = arm.initial_payload_kg();
  cfg.arm.validate();
  const int n = cfg.joint_count();
  const double dt = cfg.dt();

  // --- duration ----------------------------------------------------------------------------
  r.check(finite_positive(s.duration_s()) && s.duration_s() <= 3600.0, s, "duration_s",
          "duration_s", "must be in (0, 3600] s, got " + Resolver::num(s.duration_s()));
  cfg.steps = static_cast<std::uint64_t>(std::llround(s.duration_s() / dt));
  r.check(cfg.steps >= 1, s, "duration_s", "duration_s", "shorter than one step");

  // --- reference ---------------------------------------------------------------------------
  const pb::Reference& ref = s.reference();
  if (ref.has_sinusoids()) {
    const auto& sins = ref.sinusoids();
    r.check(sins.joint_size() == n, sins, "joint", "reference.sinusoids.joint",
            "expected one sinusoid per joint (" + std::to_string(n) + "), got " +
                std::to_string(sins.joint_size()));
    std::vector<Sinusoid> joints;
    for (int i = 0; i < n; ++i) {
      const pb::Sinusoid& j = sins.joint(i);
      const std::string p = "reference.sinusoids.joint[" + std::to_string(i) + "]";
      r.check(finite_positive(j.period_s()), sins, "joint", p + ".period_s",
              "must be > 0 s, got " + Resolver::num(j.period_s()), i);
      r.check(std::isfinite(j.offset_rad()) && std::isfinite(j.amplitude_rad()) &&
                  std::isfinite(j.phase_rad()),
              sins, "joint", p, "offset, amplitude and phase must be finite", i);
      joints.push_back({j.offset_rad(), j.amplitude_rad(), j.period_s(), j.phase_rad()});
    }
    cfg.reference = Reference(std::move(joints));
  } else {
    r.check(n == 2, s, "reference", "reference",
            "required for a " + std::to_string(n) + "-link arm (paper_eq23 is for two links)");
    cfg.reference = Reference::paper_eq23();
  }

  // --- initial state -----------------------------------------------------------------------
  const pb::InitialState& init = s.initial();
  JointVector q_d0, qdot_d0;
  cfg.reference.position(0.0, q_d0);
  cfg.reference.velocity(0.0, qdot_d0);
  cfg.q0 = q_d0;
  cfg.qdot0 = qdot_d0;
  const auto apply = [&](const google::protobuf::RepeatedField<double>& values, const char* field,
                         JointVector& target, bool add) {
    if (values.empty()) return;
    const std::string p = std::string("initial.") + field;
    r.check(values.size() == n, init, field, p,
            "expected " + std::to_string(n) + " values, got " + std::to_string(values.size()));
    for (int i = 0; i < n; ++i) {
      r.check(std::isfinite(values[i]), init, field, p, "must be finite", i);
      target[i] = add ? target[i] + values[i] : values[i];
    }
  };
  r.check(init.q_rad().empty() || init.offset_rad().empty(), init, "q_rad", "initial",
          "give q_rad or offset_rad, not both");
  r.check(init.qdot_rad_s().empty() || init.qdot_offset_rad_s().empty(), init, "qdot_rad_s",
          "initial", "give qdot_rad_s or qdot_offset_rad_s, not both");
  apply(init.q_rad(), "q_rad", cfg.q0, false);
  apply(init.offset_rad(), "offset_rad", cfg.q0, true);
  apply(init.qdot_rad_s(), "qdot_rad_s", cfg.qdot0, false);
  apply(init.qdot_offset_rad_s(), "qdot_offset_rad_s", cfg.qdot0, true);

  // --- events ------------------------------------------------------------------------------
  for (int i = 0; i < s.events_size(); ++i) {
    const pb::Event& e = s.events(i);
    const std::string p = "events[" + std::to_string(i) + "]";
    r.check(std::isfinite(e.t_s()) && e.t_s() >= 0.0 && e.t_s() < s.duration_s(), s, "events",
            p + ".t_s", "must be in [0, duration_s), got " + Resolver::num(e.t_s()), i);
    EventSpec ev;
    ev.t_s = e.t_s();
    ev.step = static_cast<std::uint64_t>(std::llround(e.t_s() / dt));
    switch (e.action_case()) {
      case pb::Event::kPayload:
        r.check(std::isfinite(e.payload().mass_kg()) && e.payload().mass_kg() >= 0.0, s, "events",
                p + ".payload.mass_kg",
                "must be >= 0 kg, got " + Resolver::num(e.payload().mass_kg()), i);
        ev.kind = EventSpec::Kind::kPayload;
        ev.value = e.payload().mass_kg();
        break;
      case pb::Event::ACTION_NOT_SET:
        r.fail(s, "events", i, p, "no action (expected payload { mass_kg: ... })");
    }
    cfg.events.push_back(ev);
  }
  std::stable_sort(cfg.events.begin(), cfg.events.end(),
                   [](const EventSpec& a, const EventSpec& b) { return a.step < b.step; });

  // --- controllers -------------------------------------------------------------------------
  // Default nominal inertia of joint i (what the gains' triple pole is designed on): the paper's
  // (10, 2) kg·m² for its arm; for any other arm the diagonal M_ii(q_d(0)), the inertia joint i
  // feels at the start pose with the other joints held.
  const plant::ArmDynamics nominal(cfg.arm);
  const JointMatrix m_start = nominal.mass_matrix(q_d0, 0.0);
  const auto default_inertia = [&](int joint) {
    return paper_arm ? controller::kPaperNominalInertia[joint] : m_start(joint, joint);
  };
  std::vector<const pb::JointController*> per_joint(static_cast<std::size_t>(n), nullptr);
  std::vector<int> index_of(static_cast<std::size_t>(n), -1);
  const pb::JointController* fallback = nullptr;
  int fallback_index = -1;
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
      r.check(fallback == nullptr, s, "controller", p + ".joint", "a second entry for joint 0", i);
      fallback = &c;
      fallback_index = i;
    } else {
      auto& slot = per_joint[c.joint() - 1];
      r.check(slot == nullptr, s, "controller", p + ".joint",
              "joint " + std::to_string(c.joint()) + " already has a controller", i);
      slot = &c;
      index_of[c.joint() - 1] = i;
    }
  }
  for (int j = 0; j < n; ++j) {
    const pb::JointController* c = per_joint[static_cast<std::size_t>(j)];
    int ci = index_of[static_cast<std::size_t>(j)];
    if (c == nullptr) {
      c = fallback;
      ci = fallback_index;
    }
    if (c == nullptr) {
      r.fail(s, "controller", -1, "controller",
             "joint " + std::to_string(j + 1) + " has no controller (add one with joint: " +
                 std::to_string(j + 1) + " or joint: 0)");
    }
    const std::string p = "controller[" + std::to_string(ci) + "]";
    const auto gains_of = [&](const pb::PidGains& g, const std::string& gp) {
      const double omega = g.has_omega_rad_s() ? g.omega_rad_s() : 20.0;
      const double inertia = g.has_nominal_inertia() ? g.nominal_inertia() : default_inertia(j);
      r.check(finite_positive(omega), s, "controller", gp + ".omega_rad_s",
              "must be > 0, got " + Resolver::num(omega), ci);
      r.check(finite_positive(inertia), s, "controller", gp + ".nominal_inertia",
              "must be > 0 kg·m², got " + Resolver::num(inertia), ci);
      controller::PidGains k = controller::triple_pole_gains(inertia, omega, dt);
      if (g.has_k1()) k[0] = g.k1();
      if (g.has_k2()) k[1] = g.k2();
      if (g.has_k3()) k[2] = g.k3();
      r.check(k.allFinite(), s, "controller", gp, "gains must be finite", ci);
      return std::make_pair(k, inertia);
    };
    ControllerSpec spec;
    switch (c->kind_case()) {
      case pb::JointController::kFixedPid:
        spec.kind = ControllerSpec::Kind::kFixedPid;
        spec.gains = gains_of(c->fixed_pid().gains(), p + ".fixed_pid.gains").first;
        break;
      case pb::JointController::kComputedTorque: {
        spec.kind = ControllerSpec::Kind::kComputedTorque;
        const auto& ct = c->computed_torque();
        spec.ct_omega = ct.has_omega_rad_s() ? ct.omega_rad_s() : 20.0;
        spec.ct_nominal_payload = ct.has_nominal_payload_kg() ? ct.nominal_payload_kg() : 0.0;
        r.check(finite_positive(spec.ct_omega), s, "controller", p + ".computed_torque.omega_rad_s",
                "must be > 0, got " + Resolver::num(spec.ct_omega), ci);
        r.check(std::isfinite(spec.ct_nominal_payload) && spec.ct_nominal_payload >= 0.0, s,
                "controller", p + ".computed_torque.nominal_payload_kg", "must be >= 0 kg", ci);
        break;
      }
      case pb::JointController::kNeuroPid: {
        spec.kind = ControllerSpec::Kind::kNeuroPid;
        const pb::NeuroPid& np = c->neuro_pid();
        const std::string variant = np.variant().empty() ? "paper" : np.variant();
        const std::string np_path = p + ".neuro_pid";
        if (variant == "paper") {
          spec.neuro = NeuroPidParams::paper();
        } else if (variant == "normalized") {
          spec.neuro = NeuroPidParams::normalized();
        } else {
          r.fail(s, "controller", ci, np_path + ".variant",
                 "unknown variant '" + variant + "' (paper or normalized)");
        }
        NeuroPidParams& q = spec.neuro;
        const auto [k0, inertia] = gains_of(np.initial_gains(), np_path + ".initial_gains");
        q.initial_gains = k0;
        spec.gains = k0;
        q.nominal_inertia = inertia;
        q.dt = dt;
        q.seed = s.seed() * 1000003ULL + static_cast<std::uint64_t>(j + 1);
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
          for (const auto& [key, value] : np.option()) {
            if (key == "gain_sign")
              q.gain_sign = controller::parse_gain_sign(value);
            else if (key == "gain_form")
              q.gain_form = controller::parse_gain_form(value);
            else if (key == "hidden_rule")
              q.hidden_rule = controller::parse_hidden_rule(value);
            else if (key == "predictor")
              q.predictor = controller::parse_predictor(value);
            else if (key == "sensitivity")
              q.sensitivity = controller::parse_sensitivity(value);
            else if (key == "stop_rule")
              q.stop_rule = controller::parse_stop_rule(value);
            else if (key == "takeover")
              q.takeover = controller::parse_takeover(value);
            else if (key == "surface_time") {
              if (value != "second" && value != "step") {
                throw ConfigError("surface_time: unknown option '" + value +
                                  "' (one of: second, step)");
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
          q.validate();
        } catch (const ConfigError& e) {
          r.fail(s, "controller", ci, np_path, e.what());
        }
        // "{joint}" in a path stands for the joint number, so one entry serves every joint.
        const auto per_joint_path = [j](std::string path) {
          const std::string token = "{joint}";
          for (auto at = path.find(token); at != std::string::npos; at = path.find(token)) {
            path.replace(at, token.size(), std::to_string(j + 1));
          }
          return path;
        };
        spec.load_weights = r.path_of(per_joint_path(np.load_weights()));
        spec.save_weights = per_joint_path(np.save_weights());  // relative to the run directory
        break;
      }
      case pb::JointController::KIND_NOT_SET:
        break;
    }
    cfg.controllers.push_back(spec);
  }

  // --- metrics, limits, measurement ------------------------------------------------------
  cfg.seed = s.seed();
  if (s.has_transient_s()) {
    r.check(std::isfinite(s.transient_s()) && s.transient_s() >= 0.0 &&
                s.transient_s() < s.duration_s(),
            s, "transient_s", "transient_s",
            "must be in [0, duration_s), got " + Resolver::num(s.transient_s()));
    cfg.transient_s = s.transient_s();
  }
  if (s.has_settle_band_rad()) {
    r.check(finite_positive(s.settle_band_rad()), s, "settle_band_rad", "settle_band_rad",
            "must be > 0 rad, got " + Resolver::num(s.settle_band_rad()));
    cfg.settle_band_rad = s.settle_band_rad();
  }
  if (s.has_torque_limit()) {
    r.check(finite_positive(s.torque_limit()), s, "torque_limit", "torque_limit",
            "must be > 0 N·m, got " + Resolver::num(s.torque_limit()));
    cfg.torque_limit = s.torque_limit();
  }
  const pb::Measurement& m = s.measurement();
  r.check(std::isfinite(m.q_noise_rad()) && m.q_noise_rad() >= 0.0, m, "q_noise_rad",
          "measurement.q_noise_rad", "must be >= 0, got " + Resolver::num(m.q_noise_rad()));
  r.check(std::isfinite(m.qdot_noise_rad_s()) && m.qdot_noise_rad_s() >= 0.0, m, "qdot_noise_rad_s",
          "measurement.qdot_noise_rad_s",
          "must be >= 0, got " + Resolver::num(m.qdot_noise_rad_s()));
  r.check(std::isfinite(m.q_quantum_rad()) && m.q_quantum_rad() >= 0.0, m, "q_quantum_rad",
          "measurement.q_quantum_rad", "must be >= 0, got " + Resolver::num(m.q_quantum_rad()));
  cfg.measurement = {m.q_noise_rad(), m.qdot_noise_rad_s(), m.q_quantum_rad()};

  // --- faults ------------------------------------------------------------------------------
  const pb::Faults& f = s.faults();
  plant::SafeHoldParams& hold = cfg.faults.safe_hold;
  if (f.fallback().empty() || f.fallback() == "brake") {
    hold.fallback = plant::Fallback::kBrake;
  } else if (f.fallback() == "hold") {
    hold.fallback = plant::Fallback::kHold;
  } else if (f.fallback() == "zero") {
    hold.fallback = plant::Fallback::kZero;
  } else {
    r.fail(f, "fallback", -1, "faults.fallback",
           "unknown fallback '" + f.fallback() + "' (brake, hold or zero)");
  }
  hold.brake_damping = JointVector::Zero(n);
  r.check(f.brake_damping_size() == 0 || f.brake_damping_size() == n, f, "brake_damping",
          "faults.brake_damping",
          "one value per joint (" + std::to_string(n) + "), got " +
              std::to_string(f.brake_damping_size()));
  for (int j = 0; j < n; ++j) {
    // Default: the damping of a 10 rad/s pole pair on the joint's nominal inertia.
    const double kd =
        f.brake_damping_size() == n ? f.brake_damping(j) : 2.0 * default_inertia(j) * 10.0;
    r.check(std::isfinite(kd) && kd >= 0.0, f, "brake_damping", "faults.brake_damping",
            "must be >= 0 N·m·s/rad, got " + Resolver::num(kd), j);
    hold.brake_damping[j] = kd;
  }
  const auto steps_of = [&](double seconds) {
    return static_cast<std::uint64_t>(std::llround(seconds / dt));
  };
  const double hold_max_s = f.has_hold_max_s() ? f.hold_max_s() : 0.5;
  r.check(std::isfinite(hold_max_s) && hold_max_s >= 0.0 && hold_max_s <= 3600.0, f, "hold_max_s",
          "faults.hold_max_s", "must be in [0, 3600] s, got " + Resolver::num(hold_max_s));
  hold.hold_max_steps = steps_of(hold_max_s);
  if (f.has_detect_periods()) {
    r.check(f.detect_periods() >= 1 && f.detect_periods() <= 1000, f, "detect_periods",
            "faults.detect_periods",
            "must be in 1..1000, got " + std::to_string(f.detect_periods()));
    hold.loss_after_steps = f.detect_periods();
  }
  if (f.has_ramp_steps()) {
    r.check(f.ramp_steps() <= 100000, f, "ramp_steps", "faults.ramp_steps",
            "must be <= 100000, got " + std::to_string(f.ramp_steps()));
    hold.ramp_steps = f.ramp_steps();
  }
  hold.torque_limit = cfg.torque_limit.value_or(1e6);
  if (f.on_loss().empty() || f.on_loss() == "hold") {
    hold.end_run_on_loss = false;
  } else if (f.on_loss() == "end") {
    hold.end_run_on_loss = true;
  } else {
    r.fail(f, "on_loss", -1, "faults.on_loss",
           "unknown policy '" + f.on_loss() + "' (hold or end)");
  }
  if (f.has_lockstep_timeout_s()) {
    r.check(finite_positive(f.lockstep_timeout_s()) && f.lockstep_timeout_s() <= 600.0, f,
            "lockstep_timeout_s", "faults.lockstep_timeout_s",
            "must be in (0, 600] s, got " + Resolver::num(f.lockstep_timeout_s()));
    cfg.faults.lockstep_timeout_s = f.lockstep_timeout_s();
  }
  if (f.has_checkpoint_period_s()) {
    r.check(finite_positive(f.checkpoint_period_s()) && steps_of(f.checkpoint_period_s()) >= 1, f,
            "checkpoint_period_s", "faults.checkpoint_period_s",
            "must be at least one step, got " + Resolver::num(f.checkpoint_period_s()));
    cfg.faults.checkpoint_period_steps = steps_of(f.checkpoint_period_s());
  } else {
    cfg.faults.checkpoint_period_steps = std::max<std::uint64_t>(1, steps_of(0.5));
  }
  for (int i = 0; i < f.script_size(); ++i) {
    const pb::Fault& x = f.script(i);
    const std::string p = "faults.script[" + std::to_string(i) + "]";
    FaultSpec fs;
    r.check(std::isfinite(x.t_s()) && x.t_s() >= 0.0 && x.t_s() < s.duration_s(), f, "script",
            p + ".t_s", "must be in [0, duration_s), got " + Resolver::num(x.t_s()), i);
    fs.t_s = x.t_s();
    fs.step = steps_of(x.t_s());
    r.check(x.joint() >= 1 && x.joint() <= static_cast<unsigned>(n), f, "script", p + ".joint",
            "must be 1.." + std::to_string(n) + ", got " + std::to_string(x.joint()), i);
    fs.joint = static_cast<int>(x.joint());
    switch (x.action_case()) {
      case pb::Fault::kKillController:
        fs.kind = FaultSpec::Kind::kKillController;
        if (x.kill_controller().has_restart_after_s()) {
          const double ra = x.kill_controller().restart_after_s();
          r.check(std::isfinite(ra) && ra >= 0.0 && ra <= 600.0, f, "script",
                  p + ".kill_controller.restart_after_s",
                  "must be in [0, 600] s, got " + Resolver::num(ra), i);
          fs.restart_after_s = ra;
        }
        break;
      case pb::Fault::kDropCommands:
      case pb::Fault::kDelayCommands: {
        const bool drop = x.action_case() == pb::Fault::kDropCommands;
        const pb::CommandWindow& w = drop ? x.drop_commands() : x.delay_commands();
        const std::string wp = p + (drop ? ".drop_commands" : ".delay_commands");
        fs.kind = drop ? FaultSpec::Kind::kDropCommands : FaultSpec::Kind::kDelayCommands;
        r.check(finite_positive(w.duration_s()) && w.duration_s() <= s.duration_s(), f, "script",
                wp + ".duration_s",
                "must be in (0, duration_s], got " + Resolver::num(w.duration_s()), i);
        fs.window_steps = std::max<std::uint64_t>(1, steps_of(w.duration_s()));
        if (drop) {
          r.check(w.delay_s() == 0.0, f, "script", wp + ".delay_s", "only for delay_commands", i);
        } else {
          r.check(finite_positive(w.delay_s()) && steps_of(w.delay_s()) >= 1 &&
                      steps_of(w.delay_s()) <= kMaxCommandDelaySteps,
                  f, "script", wp + ".delay_s",
                  "must be 1.." + std::to_string(kMaxCommandDelaySteps) + " steps, got " +
                      Resolver::num(w.delay_s()) + " s",
                  i);
          fs.delay_steps = steps_of(w.delay_s());
        }
        break;
      }
      case pb::Fault::kCorruptCommands:
        fs.kind = FaultSpec::Kind::kCorruptCommands;
        fs.count = x.corrupt_commands().count() == 0 ? 1000 : x.corrupt_commands().count();
        r.check(fs.count <= 1000000, f, "script", p + ".corrupt_commands.count",
                "at most 10^6, got " + std::to_string(fs.count), i);
        break;
      case pb::Fault::ACTION_NOT_SET:
        r.fail(f, "script", i, p,
               "no action (kill_controller, drop_commands, delay_commands or corrupt_commands)");
    }
    cfg.faults.script.push_back(fs);
  }
  std::stable_sort(cfg.faults.script.begin(), cfg.faults.script.end(),
                   [](const FaultSpec& a, const FaultSpec& b) { return a.step < b.step; });
  return cfg;
}

const char* FaultSpec::name() const {
  switch (kind) {
    case Kind::kKillController:
      return "kill_controller";
    case Kind::kDropCommands:
      return "drop_commands";
    case Kind::kDelayCommands:
      return "delay_commands";
    case Kind::kCorruptCommands:
      return "corrupt_commands";
  }
  return "?";
}

}  // namespace armloop::supervisor
