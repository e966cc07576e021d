// A scenario resolved into typed, validated run parameters: every default applied, every value
// checked. Built from the protobuf Scenario (idl/scenario.proto) by resolve_scenario(); the
// in-process runner and (later) the distributed services take only this.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/joint_vector.h"
#include "controller_service/neuro_pid_params.h"
#include "controller_service/pid_gains.h"
#include "idl/scenario.pb.h"
#include "plant_service/arm_params.h"
#include "plant_service/safe_hold.h"
#include "supervisor/reference.h"

namespace armloop::supervisor {

struct EventSpec {
  enum class Kind { kPayload };
  std::uint64_t step = 0;  // applies at the start of this step
  double t_s = 0.0;        // as written in the scenario
  Kind kind = Kind::kPayload;
  double value = 0.0;  // payload [kg]
};

struct ControllerSpec {
  enum class Kind { kFixedPid, kNeuroPid, kComputedTorque };
  Kind kind = Kind::kFixedPid;
  controller::PidGains gains = controller::PidGains::Zero();  // fixed_pid, or neuro's K0
  controller::NeuroPidParams neuro;                           // kNeuroPid
  double ct_omega = 20.0;                                     // kComputedTorque
  double ct_nominal_payload = 0.0;
  std::string load_weights;   // absolute path or empty
  std::string save_weights;   // absolute path or empty
  std::string label() const;  // "neuro_pid/paper", "fixed_pid", "computed_torque"
};

struct MeasurementSpec {
  double q_noise_rad = 0.0;
  double qdot_noise_rad_s = 0.0;
  double q_quantum_rad = 0.0;
  bool any() const { return q_noise_rad > 0 || qdot_noise_rad_s > 0 || q_quantum_rad > 0; }
};

// delay_commands holds at most this many steps of commands (a fixed ring in the controller).
inline constexpr std::uint64_t kMaxCommandDelaySteps = 256;

// A scripted fault (scenario `faults.script`), resolved to steps.
struct FaultSpec {
  enum class Kind { kKillController, kDropCommands, kDelayCommands, kCorruptCommands };
  Kind kind = Kind::kKillController;
  std::uint64_t step = 0;  // when it happens: round(t_s / dt)
  double t_s = 0.0;
  int joint = 1;                          // 1-based
  std::optional<double> restart_after_s;  // kill: restart after this long (none: never)
  std::uint64_t window_steps = 0;         // drop/delay: the window's length
  std::uint64_t delay_steps = 0;          // delay: how many steps late each command goes
  std::uint32_t count = 0;                // corrupt: how many bad commands
  const char* name() const;               // "kill_controller", "drop_commands", ...
};

// What the plant does on a lost joint, and what is scripted (docs/faults.md).
struct FaultConfig {
  plant::SafeHoldParams safe_hold;              // fallback, damping, detection, ramp
  std::optional<double> lockstep_timeout_s;     // else the plant's --hard-timeout
  std::uint64_t checkpoint_period_steps = 250;  // 0.5 s at dt = 2 ms
  std::vector<FaultSpec> script;                // sorted by step
  // True when a controller may be killed: the supervisor then takes a lost controller as a
  // fault to record, not a failed run.
  bool tolerates_loss() const { return !safe_hold.end_run_on_loss; }
};

struct RunConfig {
  std::string name;
  std::string description;
  plant::ArmParams arm;
  double initial_payload_kg = 0.0;
  Reference reference{{}};
  JointVector q0, qdot0;
  std::uint64_t steps = 0;
  std::vector<EventSpec> events;            // sorted by step
  std::vector<ControllerSpec> controllers;  // one per joint
  std::uint64_t seed = 0;
  double transient_s = 0.5;
  double settle_band_rad = 0.01;
  std::optional<double> torque_limit;
  MeasurementSpec measurement;
  FaultConfig faults;

  int joint_count() const { return arm.joint_count(); }
  double dt() const { return arm.dt; }
  std::string controller_label() const;  // one label, or "a,b" when joints differ
};

// Names the place of a field in the scenario file for error messages: "file:line: path".
// `path` is the field path as written ("controller[1].neuro_pid.alpha_u").
using Locator =
    std::function<std::string(const google::protobuf::Message& parent, const std::string& field,
                              int index, const std::string& path)>;

// Resolves and validates. Relative weight paths are taken relative to `base_dir`. Throws
// ConfigError "file:line: path: reason" (the locator supplies "file:line").
RunConfig resolve_scenario(const scenario::Scenario& s, const std::string& base_dir,
                           const Locator& where);

}  // namespace armloop::supervisor
