// `armloop run --mode lockstep|freerun`: starts the four (or 2 + n) processes of a distributed run
// on this machine — armloop-supervisor, armloop-plant, one armloop-controller per joint — waits
// for them, forwards Ctrl-C (SIGINT/SIGTERM) to each by PID, and kills by PID whatever has not
// exited within a grace period, so that no child outlives the launcher.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/cli.h"

namespace armloop::supervisor {

struct LaunchOptions {
  std::string scenario_path;
  std::string mode = "lockstep";
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  int domain = 0;
  std::string profile = "default";
  std::string log_level = "warn";
  bool figures = true;
  cli::RealtimeOptions realtime;  // passed to the plant and the controllers
};

// Returns the exit code: the supervisor's if it failed, else 1 if any other process failed,
// 130 when interrupted, 2 for a bad scenario (nothing started).
int launch_distributed(const LaunchOptions& options);

}  // namespace armloop::supervisor
