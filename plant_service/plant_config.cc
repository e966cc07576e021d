#include "plant_service/plant_config.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace armloop::plant {
namespace {

namespace pb = ::armloop::scenario;
using contract::FieldCheck;
using contract::finite_positive;

void resolve_initial_state(const pb::Scenario& s, const contract::RunBasics& b, const FieldCheck& r,
                           PlantConfig& cfg) {
  const int n = b.joint_count();
  const pb::InitialState& init = s.initial();
  b.reference.position(0.0, cfg.q0);
  b.reference.velocity(0.0, cfg.qdot0);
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
}

std::vector<EventSpec> resolve_events(const pb::Scenario& s, const contract::RunBasics& b,
                                      const FieldCheck& r) {
  std::vector<EventSpec> events;
  for (int i = 0; i < s.events_size(); ++i) {
    const pb::Event& e = s.events(i);
    const std::string p = "events[" + std::to_string(i) + "]";
    r.check(std::isfinite(e.t_s()) && e.t_s() >= 0.0 && e.t_s() < s.duration_s(), s, "events",
            p + ".t_s", "must be in [0, duration_s), got " + FieldCheck::num(e.t_s()), i);
    EventSpec ev;
    ev.t_s = e.t_s();
    ev.step = b.steps_of(e.t_s());
    switch (e.action_case()) {
      case pb::Event::kPayload:
        r.check(std::isfinite(e.payload().mass_kg()) && e.payload().mass_kg() >= 0.0, s, "events",
                p + ".payload.mass_kg",
                "must be >= 0 kg, got " + FieldCheck::num(e.payload().mass_kg()), i);
        ev.kind = EventSpec::Kind::kPayload;
        ev.value = e.payload().mass_kg();
        break;
      case pb::Event::ACTION_NOT_SET:
        r.fail(s, "events", i, p, "no action (expected payload { mass_kg: ... })");
    }
    events.push_back(ev);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const EventSpec& a, const EventSpec& c) { return a.step < c.step; });
  return events;
}

MeasurementSpec resolve_measurement(const pb::Scenario& s, const FieldCheck& r) {
  const pb::Measurement& m = s.measurement();
  r.check(std::isfinite(m.q_noise_rad()) && m.q_noise_rad() >= 0.0, m, "q_noise_rad",
          "measurement.q_noise_rad", "must be >= 0, got " + FieldCheck::num(m.q_noise_rad()));
  r.check(std::isfinite(m.qdot_noise_rad_s()) && m.qdot_noise_rad_s() >= 0.0, m, "qdot_noise_rad_s",
          "measurement.qdot_noise_rad_s",
          "must be >= 0, got " + FieldCheck::num(m.qdot_noise_rad_s()));
  r.check(std::isfinite(m.q_quantum_rad()) && m.q_quantum_rad() >= 0.0, m, "q_quantum_rad",
          "measurement.q_quantum_rad", "must be >= 0, got " + FieldCheck::num(m.q_quantum_rad()));
  return {m.q_noise_rad(), m.qdot_noise_rad_s(), m.q_quantum_rad()};
}

void resolve_safe_hold(const pb::Scenario& s, const contract::RunBasics& b, const FieldCheck& r,
                       PlantConfig& cfg) {
  const int n = b.joint_count();
  const pb::Faults& f = s.faults();
  SafeHoldParams& hold = cfg.safe_hold;
  if (f.fallback().empty() || f.fallback() == "brake") {
    hold.fallback = Fallback::kBrake;
  } else if (f.fallback() == "hold") {
    hold.fallback = Fallback::kHold;
  } else if (f.fallback() == "zero") {
    hold.fallback = Fallback::kZero;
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
        f.brake_damping_size() == n ? f.brake_damping(j) : 2.0 * b.nominal_inertia[j] * 10.0;
    r.check(std::isfinite(kd) && kd >= 0.0, f, "brake_damping", "faults.brake_damping",
            "must be >= 0 N·m·s/rad, got " + FieldCheck::num(kd), j);
    hold.brake_damping[j] = kd;
  }
  const double hold_max_s = f.has_hold_max_s() ? f.hold_max_s() : 0.5;
  r.check(std::isfinite(hold_max_s) && hold_max_s >= 0.0 && hold_max_s <= 3600.0, f, "hold_max_s",
          "faults.hold_max_s", "must be in [0, 3600] s, got " + FieldCheck::num(hold_max_s));
  hold.hold_max_steps = b.steps_of(hold_max_s);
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
  hold.torque_limit = b.torque_limit.value_or(1e6);
  if (f.on_loss().empty() || f.on_loss() == "hold") {
    hold.end_run_on_loss = false;
  } else if (f.on_loss() == "end") {
    hold.end_run_on_loss = true;
  } else {
    r.fail(f, "on_loss", -1, "faults.on_loss",
           "unknown policy '" + f.on_loss() + "' (hold or end)");
  }
  if (f.has_lockstep_timeout_s()) {
    // At least 1 ms: the plant keeps its clock in milliseconds (lockstep_barrier.h).
    r.check(std::isfinite(f.lockstep_timeout_s()) && f.lockstep_timeout_s() >= 0.001 &&
                f.lockstep_timeout_s() <= 600.0,
            f, "lockstep_timeout_s", "faults.lockstep_timeout_s",
            "must be in [0.001, 600] s, got " + FieldCheck::num(f.lockstep_timeout_s()));
    cfg.lockstep_timeout_s = f.lockstep_timeout_s();
  }
}

}  // namespace

PlantConfig resolve_plant_config(const contract::ScenarioSource& source,
                                 const contract::RunBasics& basics) {
  const pb::Scenario& s = source.proto();
  const FieldCheck& r = source.check();
  PlantConfig cfg;
  const pb::Arm& arm = s.arm();
  r.check(std::isfinite(arm.initial_payload_kg()) && arm.initial_payload_kg() >= 0.0, arm,
          "initial_payload_kg", "arm.initial_payload_kg",
          "must be >= 0 kg, got " + FieldCheck::num(arm.initial_payload_kg()));
  cfg.initial_payload_kg = arm.initial_payload_kg();
  resolve_initial_state(s, basics, r, cfg);
  cfg.events = resolve_events(s, basics, r);
  cfg.measurement = resolve_measurement(s, r);
  resolve_safe_hold(s, basics, r, cfg);
  return cfg;
}

}  // namespace armloop::plant
