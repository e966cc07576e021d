// armloop-plant's DDS adapter: owns the arm (plant core + sensor), publishes PlantState and each
// joint's JointState every step, applies the joints' JointCommands and the supervisor's
// ScenarioEvents at their effective step, in lockstep or on the wall clock (freerun). The sync
// contract it implements is in docs/architecture.md.
#pragma once

#include <chrono>
#include <string>

namespace armloop::plant {

struct PlantNodeOptions {
  int domain = 0;
  std::string profile = "default";
  std::chrono::milliseconds scenario_timeout{30000};  // waiting for the supervisor's scenario
  std::chrono::milliseconds ready_timeout{30000};     // waiting for every controller to match
  std::chrono::milliseconds soft_timeout{100};        // lockstep: warn and count
  std::chrono::milliseconds hard_timeout{5000};       // lockstep: end the run, incomplete
};

// Runs one run. Returns the process exit code (0 done, 1 failed, 2 bad scenario).
int run_plant_node(const PlantNodeOptions& options);

}  // namespace armloop::plant
