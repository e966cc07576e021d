// A joint's part of a run, resolved by its controller from the scenario (run_contract/): which
// controller runs the joint and with what parameters: the fixed PID's gains, the neuro-PID's
// (eqs. 3-18, controller_service/neuro_pid_params.h), computed torque's, and the weight
// checkpoints it loads and saves. Each controller process resolves only its own joint.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "controller_service/neuro_ff_params.h"
#include "controller_service/neuro_pid_params.h"
#include "controller_service/pid_gains.h"
#include "run_contract/run_basics.h"
#include "run_contract/scenario_file.h"

namespace armloop::controller {

struct ControllerSpec {
  enum class Kind { kFixedPid, kNeuroPid, kComputedTorque, kNeuroFf };
  Kind kind = Kind::kFixedPid;
  PidGains gains = PidGains::Zero();  // fixed_pid, or neuro's K0
  // How `gains` were made: a triple pole at `omega` on `inertia` (pid_gains.h), unless the file
  // set one of K1..K3 itself. The load-time stability check scales omega to find the largest
  // stable one (supervisor/loop_stability.h). Unused by computed_torque.
  struct GainDesign {
    double inertia = 0.0;  // J [kg·m²]
    double omega = 0.0;    // ω [rad/s]
    bool overridden = false;
  };
  GainDesign design;
  int entry = -1;          // the index of its `controller` entry in the file (messages name it)
  NeuroPidParams neuro;    // kNeuroPid
  NeuroFfParams ff;        // kNeuroFf
  double ct_omega = 20.0;  // kComputedTorque
  double ct_nominal_payload = 0.0;
  // The joint's |u| limit [N·m] (RunBasics::torque_limit_of): the PIDs stop integrating while
  // their torque is beyond it (anti-windup, docs/method.md); none: no limit.
  std::optional<double> torque_limit;
  std::string load_weights;     // taken from the scenario's folder; empty: none
  std::string load_weights_at;  // "scenario:line: controller[i].neuro_pid.load_weights": messages
  std::string save_weights;     // relative to the run directory (or absolute); empty: none
  std::string label() const;    // "neuro_pid/paper", "fixed_pid", "computed_torque", "neuro_ff"
  // Reads the whole arm's state (PlantState), not only its joint's.
  bool centralized() const { return kind == Kind::kComputedTorque; }
};

// Joint `joint`'s (0-based) controller: its own `controller` entry, else the joint-0 entry.
// Validates every entry's joint number first (a second entry for a joint, a joint beyond the
// arm). Throws ConfigError "file:line: path: reason".
ControllerSpec resolve_controller(const contract::ScenarioSource& source,
                                  const contract::RunBasics& basics, int joint);
// Every joint's, in joint order.
std::vector<ControllerSpec> resolve_controllers(const contract::ScenarioSource& source,
                                                const contract::RunBasics& basics);

}  // namespace armloop::controller
