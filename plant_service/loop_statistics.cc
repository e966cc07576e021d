#include "plant_service/loop_statistics.h"

#include <algorithm>
#include <cmath>

#include "common/percentile.h"

namespace armloop::plant {

LoopStatisticsAccumulator::LoopStatisticsAccumulator(std::uint64_t steps, int joints,
                                                     double nominal_period_us)
    : nominal_period_us_(nominal_period_us) {
  latencies_us_.reserve(steps * static_cast<std::uint64_t>(joints));
  if (nominal_period_us_ > 0.0) jitter_us_.reserve(steps);
  scratch_.reserve(std::max(latencies_us_.capacity(), jitter_us_.capacity()));
}

void LoopStatisticsAccumulator::Moments::add(double x) {
  min = n == 0 ? x : std::min(min, x);
  max = n == 0 ? x : std::max(max, x);
  ++n;
  sum += x;
  sum_sq += x * x;
}

void LoopStatisticsAccumulator::add_step(Clock::time_point t) {
  if (run_steps_ > 0) {
    const double us = std::chrono::duration<double, std::micro>(t - last_step_).count();
    run_period_.add(us);
    window_period_.add(us);
    if (nominal_period_us_ > 0.0 && jitter_us_.size() < jitter_us_.capacity()) {
      jitter_us_.push_back(std::abs(us - nominal_period_us_));
    }
  }
  last_step_ = t;
  ++run_steps_;
  ++window_steps_;
}

void LoopStatisticsAccumulator::add_latency(double us) {
  if (latencies_us_.size() < latencies_us_.capacity()) latencies_us_.push_back(us);
}

double LoopStatisticsAccumulator::percentile(const std::vector<double>& v, std::size_t from,
                                             double p, std::vector<double>& scratch) {
  if (from >= v.size()) return 0.0;
  return nearest_rank(v.data() + from, v.data() + v.size(), p, scratch);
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
  s.latency_p50_us(percentile(latencies_us_, from, 0.50, scratch_));
  s.latency_p99_us(percentile(latencies_us_, from, 0.99, scratch_));
  s.latency_p999_us(percentile(latencies_us_, from, 0.999, scratch_));
  s.latency_max_us(percentile(latencies_us_, from, 1.0, scratch_));
  const std::size_t jfrom = whole_run ? 0 : window_first_jitter_;
  s.jitter_p50_us(percentile(jitter_us_, jfrom, 0.50, scratch_));
  s.jitter_p99_us(percentile(jitter_us_, jfrom, 0.99, scratch_));
  s.jitter_p999_us(percentile(jitter_us_, jfrom, 0.999, scratch_));
  s.jitter_max_us(percentile(jitter_us_, jfrom, 1.0, scratch_));
  s.missed_deadlines(whole_run ? missed_deadlines_ : window_missed_deadlines_);
  s.soft_timeouts(whole_run ? soft_timeouts_ : window_soft_timeouts_);
  s.max_command_age(static_cast<std::uint32_t>(max_command_age_));
  if (!whole_run) {
    window_period_ = Moments{};
    window_steps_ = 0;
    window_missed_deadlines_ = 0;
    window_soft_timeouts_ = 0;
    window_first_latency_ = latencies_us_.size();
    window_first_jitter_ = jitter_us_.size();
    window_start_ = Clock::now();
  }
  return s;
}

}  // namespace armloop::plant
