// The part of a run every process agrees on, resolved from the scenario by each of them with this
// one code: the arm and its step, the run's length, the reference every joint follows, the seed,
// the torque limit, the scripted faults and the checkpoint period. Each service resolves the rest
// itself from the same ScenarioSource: the plant its initial state, events, sensor and safe hold
// (plant_service/plant_config.h), a controller its joint's controller
// (controller_service/controller_config.h), the supervisor its metrics (supervisor/run_config.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/joint_vector.h"
#include "plant_service/arm_params.h"
#include "run_contract/reference.h"
#include "run_contract/scenario_file.h"

namespace armloop::contract {

// delay_commands holds at most this many steps of commands (a fixed ring in the controller).
inline constexpr std::uint64_t kMaxCommandDelaySteps = 256;

// The most a run may record: steps × joints, one record row per joint and step. The record is
// held whole in memory (the in-process runner, the supervisor's recorder: 120 bytes a joint-step,
// 0.5 GB at the limit) and written as record.csv (about 290 bytes a joint-step, 1.2 GB at the
// limit), so a run beyond it would exhaust memory or disk rather than finish. It keeps the
// paper's two-link arm at its 500 Hz for every duration_s (3600 s: 1.8 M steps, 3.6 M
// joint-steps); a six-link arm at 500 Hz may run 22 minutes.
inline constexpr std::uint64_t kMaxRecordJointSteps = 4'000'000;

// A scripted fault (scenario `faults.script`), resolved to steps. The supervisor's launcher kills
// and restarts controllers and sends corrupt commands; a controller drops or delays its own.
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

// The torque the plant applies for a commanded u: clamped to the scenario's limit, if any. The
// controllers, the in-process runner and the recorder all limit with this.
inline double limited_torque(const std::optional<double>& limit, double u) {
  return limit ? std::clamp(u, -*limit, *limit) : u;
}

struct RunBasics {
  std::string name;
  std::string description;
  plant::ArmParams arm;
  Reference reference{{}};
  std::uint64_t steps = 0;
  std::uint64_t seed = 0;
  std::optional<double> torque_limit;       // [N·m], on every joint (unless joint_torque_limits)
  std::vector<double> joint_torque_limits;  // [N·m] per joint, base to tip; empty: torque_limit
  // Per joint, the inertia that gains and brakes are designed on when the scenario gives none:
  // the paper's (10, 2) kg·m² for its arm, else M_jj(q_d(0)), the inertia joint j feels at the
  // start pose with the other joints held.
  JointVector nominal_inertia;
  // Per joint, the largest M_jj along the reference (sampled every 0.1 s over the run) at any of
  // the scenario's payloads (the initial one, each event's): what `design_inertia: "heaviest"`
  // places the gains on.
  JointVector heaviest_inertia;
  // How many readers of the whole arm's state (PlantState) a run has: the recorder, and each
  // joint whose controller is centralized (computed torque). The plant waits for them all.
  int plant_state_readers = 1;
  std::vector<FaultSpec> fault_script;          // sorted by step
  std::uint64_t checkpoint_period_steps = 250;  // 0.5 s at dt = 2 ms

  int joint_count() const { return arm.joint_count(); }
  double dt() const { return arm.dt; }
  // round(seconds / dt), saturated: 0 for a negative or NaN time, the largest beyond 2^63 (a
  // bound any caller refuses; llround there would be undefined).
  std::uint64_t steps_of(double seconds) const {
    const double n = std::round(seconds / dt());
    if (!(n >= 0.0)) return 0;
    if (n >= 9.2e18) return std::numeric_limits<std::uint64_t>::max();
    return static_cast<std::uint64_t>(n);
  }
  // Joint j's (0-based) |u| limit: its own, else the one of every joint, else none.
  std::optional<double> torque_limit_of(int j) const {
    if (!joint_torque_limits.empty()) return joint_torque_limits[static_cast<std::size_t>(j)];
    return torque_limit;
  }
  // Every joint's, in joint order.
  std::vector<std::optional<double>> torque_limits() const {
    std::vector<std::optional<double>> l;
    for (int j = 0; j < joint_count(); ++j) l.push_back(torque_limit_of(j));
    return l;
  }
  // The torque the plant applies to joint j (0-based) for a commanded u (limited_torque).
  double applied_torque(int j, double u) const { return limited_torque(torque_limit_of(j), u); }
};

// Resolves and validates name, arm, duration, reference, seed, torque limit, fault script and
// checkpoint period. Throws ConfigError "file:line: path: reason".
RunBasics resolve_basics(const ScenarioSource& source);

}  // namespace armloop::contract
