// armloop-controller's DDS adapter: the controller of one joint. Reads only its own joint's
// JointState (its joint's DDS partition), plus the scenario; writes its JointCommand (with the
// step's diagnostics inside) every step, and its learned weights (JointCheckpoint) at the end. The
// centralized baseline computed_torque also reads PlantState (the whole arm), as it must.
//
// The node holds the DDS entities, the threads and the logging; what it decides is in pure classes
// with their own unit tests (tests/controller_service/): the answer to a state (StepResponder), the
// checkpoints and the resume point (CheckpointKeeper), the scripted drop and delay windows
// (CommandFaults), and what the plant's status means for the run (PlantWatch).
#pragma once

#include <chrono>
#include <string>

namespace armloop::controller {

struct ControllerNodeOptions {
  int joint = 1;  // 1-based, as on the wire
  int domain = 0;
  std::string profile = "default";
  std::chrono::milliseconds scenario_timeout{30000};
  std::chrono::milliseconds ready_timeout{30000};
  std::chrono::milliseconds idle_timeout{10000};  // no state for this long: the plant is gone
  std::chrono::steady_clock::time_point started =
      std::chrono::steady_clock::now();  // process start
};

// Runs one run. Returns the exit code (0 done, 1 failed, 2 bad scenario or joint).
int run_controller_node(const ControllerNodeOptions& options);

}  // namespace armloop::controller
