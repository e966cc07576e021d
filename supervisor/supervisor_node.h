// armloop-supervisor's DDS side: publishes the scenario (durable), waits until the plant and
// every joint's controller hold it and are matched (the ready handshake), starts the run and
// injects its events, records every step of state and commands (with the controllers'
// diagnostics inside) as they arrive, and
// writes the run directory from what it received, nothing else. docs/architecture.md has the
// sync contract.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace armloop::supervisor {

struct SupervisorOptions {
  std::string scenario_path;
  std::string mode = "lockstep";  // or "freerun"
  std::string out_dir;            // default runs/<scenario name>
  std::optional<std::uint64_t> seed;
  int domain = 0;
  std::string profile = "default";
  bool figures = true;
  std::chrono::milliseconds ready_timeout{30000};  // the plant and every controller ready
  std::chrono::milliseconds stall_timeout{10000};  // no sample at all for this long: failed
};

// Returns the exit code: 0 complete, 1 failed or incomplete, 2 bad scenario or flags.
int run_supervisor_node(const SupervisorOptions& options);

}  // namespace armloop::supervisor
