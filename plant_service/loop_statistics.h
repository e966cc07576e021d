// The plant loop's timing, accumulated per step without allocation (storage reserved up front):
// period (between the times add_step is given: the step's end in lockstep, the wake-up in
// freerun), its jitter |period − nominal| (freerun: nominal = dt), state-to-command latency, soft
// timeouts (lockstep), missed deadlines and command age (freerun). Published about once a second as
// LoopStatistics, and once for the whole run at the end (participant "plant-run"), which the
// supervisor's summary reports.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "idl/armloopPubSubTypes.h"

namespace armloop::plant {

class LoopStatisticsAccumulator {
 public:
  using Clock = std::chrono::steady_clock;
  // Room for `steps` periods and steps × joints latencies; nominal_period_us > 0 also keeps the
  // jitter of each period against it (percentiles need every sample).
  LoopStatisticsAccumulator(std::uint64_t steps, int joints, double nominal_period_us = 0.0);

  void add_step(Clock::time_point t);
  void add_latency(double us);
  void add_soft_timeout() {
    ++soft_timeouts_;
    ++window_soft_timeouts_;
  }
  void add_missed_deadline() {
    ++missed_deadlines_;
    ++window_missed_deadlines_;
  }
  void add_command_age(std::uint64_t steps) {
    max_command_age_ = std::max(max_command_age_, steps);
  }

  bool window_due() const { return Clock::now() - window_start_ >= std::chrono::seconds(1); }
  // The window's (or the whole run's) statistics; a window sample starts the next window. Counts
  // of missed deadlines and soft timeouts are the window's too (armloop top showed the run's
  // under "last second": 617 after 583, 595, 616); max_command_age is the run's so far.
  msg::LoopStatistics sample(bool whole_run);

 private:
  struct Moments {
    std::uint64_t n = 0;
    double sum = 0, sum_sq = 0, min = 0, max = 0;
    void add(double x);
  };
  static double percentile(const std::vector<double>& v, std::size_t from, double p,
                           std::vector<double>& scratch);

  std::vector<double> latencies_us_;  // the whole run's, in arrival order
  std::vector<double> jitter_us_;     // |period − nominal| of the whole run (nominal > 0)
  std::vector<double> scratch_;       // for percentiles, capacity of the larger
  std::size_t window_first_latency_ = 0, window_first_jitter_ = 0;
  double nominal_period_us_ = 0.0;
  Moments run_period_, window_period_;
  Clock::time_point last_step_{}, window_start_ = Clock::now(), run_start_ = Clock::now();
  std::uint64_t window_steps_ = 0, run_steps_ = 0;
  std::uint32_t soft_timeouts_ = 0, missed_deadlines_ = 0;  // the whole run's
  std::uint32_t window_soft_timeouts_ = 0, window_missed_deadlines_ = 0;
  std::uint64_t max_command_age_ = 0;
};

}  // namespace armloop::plant
