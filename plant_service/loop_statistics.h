// The plant loop's timing, accumulated per step without allocation (storage reserved up front):
// period (step start to step start), state-to-command latency, soft timeouts (lockstep), missed
// deadlines and command age (freerun). Published about once a second as LoopStatistics, and
// once for the whole run at the end (participant "plant-run"), which the supervisor's summary
// reports.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "idl/armloopPubSubTypes.h"

namespace armloop::plant {

class LoopStatisticsAccumulator {
 public:
  using Clock = std::chrono::steady_clock;
  LoopStatisticsAccumulator(std::uint64_t steps, int joints);

  void add_step(Clock::time_point step_end);
  void add_latency(double us);
  void add_soft_timeout() { ++soft_timeouts_; }
  void add_missed_deadline() { ++missed_deadlines_; }
  void add_command_age(std::uint64_t steps) {
    max_command_age_ = std::max(max_command_age_, steps);
  }

  bool window_due() const { return Clock::now() - window_start_ >= std::chrono::seconds(1); }
  // The window's (or the whole run's) statistics; a window sample starts the next window.
  msg::LoopStatistics sample(bool whole_run);

 private:
  struct Moments {
    std::uint64_t n = 0;
    double sum = 0, sum_sq = 0, min = 0, max = 0;
    void add(double x);
  };
  double percentile(std::size_t from, double p);

  std::vector<double> latencies_us_;  // the whole run's, in arrival order
  std::vector<double> scratch_;       // for percentiles, same capacity
  std::size_t window_first_latency_ = 0;
  Moments run_period_, window_period_;
  Clock::time_point last_step_{}, window_start_ = Clock::now(), run_start_ = Clock::now();
  std::uint64_t window_steps_ = 0, run_steps_ = 0;
  std::uint32_t soft_timeouts_ = 0, missed_deadlines_ = 0;
  std::uint64_t max_command_age_ = 0;
};

}  // namespace armloop::plant
