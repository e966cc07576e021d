// Operator tools that watch a running bench without disturbing it: every reader is BEST_EFFORT
// (a reliable writer never waits for it) except the durable scenario and status, which are read
// once per sample.
//   armloop echo TOPIC [--joint N]   one line per sample of one topic
//   armloop top [--once]             participants, topic rates and gaps, the loop statistics, and
//                                    per joint the error, torque, gains, adaptation and safe hold
#pragma once

#include <string>

namespace armloop::supervisor {

struct MonitorOptions {
  int domain = 0;
  std::string profile = "default";
  double duration_s =
      0;              // echo: stop after this long (0: until Ctrl-C); top --once: observe this long
  long count = 0;     // echo: stop after this many samples (0: no limit)
  int joint = 0;      // echo: only this joint (keyed topics; 0: all)
  bool once = false;  // top: print one snapshot and exit
};

// The topics `echo` knows, by short name: plant_state, joint_state, joint_command,
// status, events, loop_statistics, scenario, checkpoint.
int echo_command(const std::string& topic, const MonitorOptions& options);
int top_command(const MonitorOptions& options);

}  // namespace armloop::supervisor
