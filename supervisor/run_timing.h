// How long a run took and how its loop kept time: the summary's timing (summary.json "timing"),
// filled by the runner (in-process: wall time only; distributed: the plant's loop statistics and
// the processes' status).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace armloop::supervisor {

// A process of a distributed run, as its status reported it.
struct ProcessInfo {
  std::string participant;  // "plant", "controller-1", ...
  std::string host;
  std::uint32_t pid = 0;
  double startup_s = 0;  // process start -> ready [s]
};

// The plant's loop statistics over a distributed run (from its LoopStatistics samples).
struct LoopTiming {
  double latency_p50_us = 0, latency_p99_us = 0, latency_p999_us = 0;  // state out -> command in
  double latency_max_us = 0;
  double period_mean_us = 0, period_stddev_us = 0, period_max_us = 0;  // step start to start
  // freerun: |period − dt|, the period between the plant's wake-ups (nearest-rank percentiles)
  double jitter_p50_us = 0, jitter_p99_us = 0, jitter_p999_us = 0, jitter_max_us = 0;
  std::uint64_t missed_deadlines = 0;       // freerun overruns
  std::uint64_t soft_timeouts = 0;          // lockstep slow waits
  std::uint64_t max_command_age_steps = 0;  // freerun: stalest command
};

struct RunTiming {
  double wall_time_s = 0;
  double steps_per_second = 0;
  std::optional<LoopTiming> loop;      // distributed runs only
  std::optional<double> first_step_s;  // distributed: supervisor process start -> run start
  std::vector<ProcessInfo> processes;  // distributed runs only
};

}  // namespace armloop::supervisor
