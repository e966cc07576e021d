#include "plant_service/loop_statistics.h"

#include <algorithm>
#include <cmath>

namespace armloop::plant {

LoopStatisticsAccumulator::LoopStatisticsAccumulator(std::uint64_t steps, int joints) {
  latencies_us_.reserve(steps * static_cast<std::uint64_t>(joints));
  scratch_.reserve(latencies_us_.capacity());
}

void LoopStatisticsAccumulator::Moments::add(double x) {
  min = n == 0 ? x : std::min(min, x);
  max = n == 0 ? x : std::max(max, x);
  ++n;
  sum += x;
  sum_sq += x * x;
}

void LoopStatisticsAccumulator::add_step(Clock::time_point step_end) {
  if (run_steps_ > 0) {
    const double us = std::chrono::duration<double, std::micro>(step_end - last_step_).count();
    run_period_.add(us);
    window_period_.add(us);
  }
  last_step_ = step_end;
  ++run_steps_;
  ++window_steps_;
}

void LoopStatisticsAccumulator::add_latency(double us) {
  if (latencies_us_.size() < latencies_us_.capacity()) latencies_us_.push_back(us);
}

double LoopStatisticsAccumulator::percentile(std::size_t from, double p) {
  if (from >= latencies_us_.size()) return 0.0;
  scratch_.assign(latencies_us_.begin() + static_cast<std::ptrdiff_t>(from), latencies_us_.end());
  const auto rank =
      static_cast<std::size_t>(std::ceil(p * static_cast<double>(scratch_.size()))) - 1;
  const auto nth =
      scratch_.begin() + static_cast<std::ptrdiff_t>(std::min(rank, scratch_.size() - 1));
  std::nth_element(scratch_.begin(), nth, scratch_.end());
  return *nth;
}

msg::LoopStatistics LoopStatisticsAccumulator::sample(bool whole_run) {
  const Moments& m = whole_run ? run_period_ : window_period_;
  const std::size_t from = whole_run ? 0 : window_first_latency_;
  msg::LoopStatistics s;
  s.steps(static_cast<std::uint32_t>(whole_run ? run_steps_ : window_steps_));
  s.window_s(std::chrono::duration<double>(Clock::now() - (whole_run ? run_start_ : window_start_))
                 .count());
  if (m.n > 0) {
    const double mean = m.sum / static_cast<double>(m.n);
    s.period_mean_us(mean);
    s.period_min_us(m.min);
    s.period_max_us(m.max);
    s.period_stddev_us(std::sqrt(std::max(0.0, m.sum_sq / static_cast<double>(m.n) - mean * mean)));
  }
  s.latency_p50_us(percentile(from, 0.50));
  s.latency_p99_us(percentile(from, 0.99));
  s.latency_max_us(percentile(from, 1.0));
  s.missed_deadlines(missed_deadlines_);
  s.soft_timeouts(soft_timeouts_);
  s.max_command_age(static_cast<std::uint32_t>(max_command_age_));
  if (!whole_run) {
    window_period_ = Moments{};
    window_steps_ = 0;
    window_first_latency_ = latencies_us_.size();
    window_start_ = Clock::now();
  }
  return s;
}

}  // namespace armloop::plant
