// The plant's part of a run, resolved by the plant from the scenario (run_contract/): where the
// arm starts, its payload events, its sensor, and what it does when a joint's controller is lost.
// The plant reads only this and the run's basics (run_contract/run_basics.h); it knows no
// controller kinds.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/joint_vector.h"
#include "plant_service/divergence.h"
#include "plant_service/safe_hold.h"
#include "run_contract/run_basics.h"
#include "run_contract/scenario_file.h"

namespace armloop::plant {

struct EventSpec {
  enum class Kind { kPayload };
  std::uint64_t step = 0;  // applies at the start of this step
  double t_s = 0.0;        // as written in the scenario
  Kind kind = Kind::kPayload;
  double value = 0.0;  // payload [kg]
};

struct MeasurementSpec {
  double q_noise_rad = 0.0;
  double qdot_noise_rad_s = 0.0;
  double q_quantum_rad = 0.0;
  bool any() const { return q_noise_rad > 0 || qdot_noise_rad_s > 0 || q_quantum_rad > 0; }
};

struct PlantConfig {
  double initial_payload_kg = 0.0;
  JointVector q0, qdot0;                     // initial state; default the reference's at t = 0
  std::vector<EventSpec> events;             // sorted by step
  MeasurementSpec measurement;               // the encoders' noise and quantization
  SafeHoldParams safe_hold;                  // fallback, damping, detection, ramp (docs/faults.md)
  std::optional<double> lockstep_timeout_s;  // else the plant's --hard-timeout
  DivergenceBounds divergence;               // beyond these the run stops: diverged
  // True when a controller may be lost without ending the run: the supervisor then takes a lost
  // controller as a fault to record, not a failed run.
  bool tolerates_loss() const { return !safe_hold.end_run_on_loss; }
};

// Resolves and validates arm.initial_payload_kg, initial, events, measurement and the plant's
// faults (fallback, brake damping, hold, detection, ramp, on_loss, lockstep timeout) and
// the divergence bounds. Throws
// ConfigError "file:line: path: reason".
PlantConfig resolve_plant_config(const contract::ScenarioSource& source,
                                 const contract::RunBasics& basics);

}  // namespace armloop::plant
