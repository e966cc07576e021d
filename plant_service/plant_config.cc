#include "plant_service/plant_config.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "plant_service/plant_params.h"

namespace armloop::plant {
namespace {

namespace pb = ::armloop::scenario;
using contract::FieldCheck;
using contract::ParamReader;
using contract::ParamSpec;

// The parameters this file reads (plant_params.h).
const ParamSpec& kInitialPayload = params::kArm["initial_payload_kg"];
const ParamSpec& kEventTime = params::kEvent["t_s"];
const ParamSpec& kPayloadMass = params::kPayloadChange["mass_kg"];
const ParamSpec& kQNoise = params::kMeasurement["q_noise_rad"];
const ParamSpec& kQdotNoise = params::kMeasurement["qdot_noise_rad_s"];
const ParamSpec& kQQuantum = params::kMeasurement["q_quantum_rad"];
const ParamSpec& kFallback = params::kFaults["fallback"];
const ParamSpec& kBrakeDamping = params::kFaults["brake_damping"];
const ParamSpec& kHoldMax = params::kFaults["hold_max_s"];
const ParamSpec& kDetectPeriods = params::kFaults["detect_periods"];
const ParamSpec& kRampSteps = params::kFaults["ramp_steps"];
const ParamSpec& kOnLoss = params::kFaults["on_loss"];
const ParamSpec& kLockstepTimeout = params::kFaults["lockstep_timeout_s"];
const ParamSpec& kMaxAbsQ = params::kDivergence["max_abs_q_rad"];
const ParamSpec& kMaxAbsQdot = params::kDivergence["max_abs_qdot_rad_s"];

void resolve_initial_state(const pb::Scenario& s, const contract::RunBasics& b, const FieldCheck& r,
                           PlantConfig& cfg) {
  const int n = b.joint_count();
  const pb::InitialState& init = s.initial();
  b.reference.position(0.0, cfg.q0);
  b.reference.velocity(0.0, cfg.qdot0);
  const ParamReader rd(r, init, "initial");
  const auto apply = [&](const char* field, JointVector& target, bool add) {
    const ParamSpec& spec = params::kInitialState[field];
    const int size = rd.size(spec);
    if (size == 0) return;
    r.check(size == n, init, field, rd.path_of(spec),
            "expected " + std::to_string(n) + " values, got " + std::to_string(size));
    for (int i = 0; i < n; ++i) {
      const double v = rd.read<double>(spec, i);
      target[i] = add ? target[i] + v : v;
    }
  };
  r.check(init.q_rad().empty() || init.offset_rad().empty(), init, "q_rad", "initial",
          "give q_rad or offset_rad, not both");
  r.check(init.qdot_rad_s().empty() || init.qdot_offset_rad_s().empty(), init, "qdot_rad_s",
          "initial", "give qdot_rad_s or qdot_offset_rad_s, not both");
  apply("q_rad", cfg.q0, false);
  apply("offset_rad", cfg.q0, true);
  apply("qdot_rad_s", cfg.qdot0, false);
  apply("qdot_offset_rad_s", cfg.qdot0, true);
}

std::vector<EventSpec> resolve_events(const pb::Scenario& s, const contract::RunBasics& b,
                                      const FieldCheck& r) {
  std::vector<EventSpec> events;
  const contract::RunLimits limits{s.duration_s(), b.joint_count()};
  for (int i = 0; i < s.events_size(); ++i) {
    const pb::Event& e = s.events(i);
    const std::string p = "events[" + std::to_string(i) + "]";
    ParamReader event(r, e, p, limits);
    event.in_element(s, "events", i);
    EventSpec ev;
    ev.t_s = event.read<double>(kEventTime);
    ev.step = b.steps_of(ev.t_s);
    switch (e.action_case()) {
      case pb::Event::kPayload: {
        ParamReader payload(r, e.payload(), p + ".payload", limits);
        payload.in_element(s, "events", i);
        ev.kind = EventSpec::Kind::kPayload;
        ev.value = payload.read<double>(kPayloadMass);
        break;
      }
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
  const ParamReader rd(r, s.measurement(), "measurement");
  MeasurementSpec m;
  m.q_noise_rad = rd.read<double>(kQNoise);
  m.qdot_noise_rad_s = rd.read<double>(kQdotNoise);
  m.q_quantum_rad = rd.read<double>(kQQuantum);
  return m;
}

void resolve_safe_hold(const pb::Scenario& s, const contract::RunBasics& b, const FieldCheck& r,
                       PlantConfig& cfg) {
  const int n = b.joint_count();
  const pb::Faults& f = s.faults();
  SafeHoldParams& hold = cfg.safe_hold;
  const ParamReader rd(r, f, "faults");
  const std::string fallback = rd.read<std::string>(kFallback);
  if (fallback == "brake") {
    hold.fallback = Fallback::kBrake;
  } else if (fallback == "hold") {
    hold.fallback = Fallback::kHold;
  } else if (fallback == "zero") {
    hold.fallback = Fallback::kZero;
  } else {
    rd.fail(kFallback, "unknown fallback '" + fallback + "' (brake, hold or zero)");
  }
  hold.brake_damping = JointVector::Zero(n);
  const int dampings = rd.size(kBrakeDamping);
  r.check(dampings == 0 || dampings == n, f, "brake_damping", rd.path_of(kBrakeDamping),
          "one value per joint (" + std::to_string(n) + "), got " + std::to_string(dampings));
  for (int j = 0; j < n; ++j) {
    // Default: the damping of a 10 rad/s pole pair on the joint's nominal inertia.
    const double kd = dampings == n ? rd.get<double>(kBrakeDamping, j).value()
                                    : 2.0 * b.nominal_inertia[j] * 10.0;
    rd.check(kBrakeDamping, kd, j);  // the file's, or the computed default
    hold.brake_damping[j] = kd;
  }
  hold.hold_max_steps = b.steps_of(rd.read<double>(kHoldMax));
  hold.loss_after_steps = rd.read<std::uint32_t>(kDetectPeriods);
  hold.ramp_steps = rd.read<std::uint32_t>(kRampSteps);
  hold.torque_limits = JointVector(b.joint_count());
  for (int j = 0; j < b.joint_count(); ++j) {
    hold.torque_limits[j] = b.torque_limit_of(j).value_or(1e6);
  }
  const std::string on_loss = rd.read<std::string>(kOnLoss);
  if (on_loss == "hold") {
    hold.end_run_on_loss = false;
  } else if (on_loss == "end") {
    hold.end_run_on_loss = true;
  } else {
    rd.fail(kOnLoss, "unknown policy '" + on_loss + "' (hold or end)");
  }
  cfg.lockstep_timeout_s = rd.read_optional<double>(kLockstepTimeout);
}

}  // namespace

PlantConfig resolve_plant_config(const contract::ScenarioSource& source,
                                 const contract::RunBasics& basics) {
  const pb::Scenario& s = source.proto();
  const FieldCheck& r = source.check();
  PlantConfig cfg;
  cfg.initial_payload_kg = ParamReader(r, s.arm(), "arm").read<double>(kInitialPayload);
  resolve_initial_state(s, basics, r, cfg);
  cfg.events = resolve_events(s, basics, r);
  cfg.measurement = resolve_measurement(s, r);
  resolve_safe_hold(s, basics, r, cfg);
  const ParamReader bounds(r, s.divergence(), "divergence");
  cfg.divergence.max_abs_q_rad = bounds.read<double>(kMaxAbsQ);
  cfg.divergence.max_abs_qdot_rad_s = bounds.read<double>(kMaxAbsQdot);
  return cfg;
}

}  // namespace armloop::plant
