// LoopStatisticsAccumulator: period moments, latency percentiles, windows and counters.
#include "plant_service/loop_statistics.h"

#include <gtest/gtest.h>

namespace armloop::plant {
namespace {

using Clock = LoopStatisticsAccumulator::Clock;

TEST(LoopStatisticsTest, PeriodMomentsFromStepTimes) {
  LoopStatisticsAccumulator acc(10, 1);
  const Clock::time_point t0 = Clock::now();
  // Periods 1000, 3000, 2000 us.
  acc.add_step(t0);
  acc.add_step(t0 + std::chrono::microseconds(1000));
  acc.add_step(t0 + std::chrono::microseconds(4000));
  acc.add_step(t0 + std::chrono::microseconds(6000));
  const msg::LoopStatistics s = acc.sample(true);
  EXPECT_EQ(s.steps(), 4u);
  EXPECT_NEAR(s.period_mean_us(), 2000.0, 1e-9);
  EXPECT_NEAR(s.period_min_us(), 1000.0, 1e-9);
  EXPECT_NEAR(s.period_max_us(), 3000.0, 1e-9);
  EXPECT_NEAR(s.period_stddev_us(), std::sqrt(2.0e6 / 3.0), 1e-6);
}

TEST(LoopStatisticsTest, LatencyPercentilesAreNearestRank) {
  LoopStatisticsAccumulator acc(100, 1);
  for (int i = 100; i >= 1; --i) acc.add_latency(static_cast<double>(i));  // 1..100 us
  const msg::LoopStatistics s = acc.sample(true);
  EXPECT_EQ(s.latency_p50_us(), 50.0);
  EXPECT_EQ(s.latency_p99_us(), 99.0);
  EXPECT_EQ(s.latency_max_us(), 100.0);
}

TEST(LoopStatisticsTest, WindowsRestartWhileTheRunKeepsEverything) {
  LoopStatisticsAccumulator acc(10, 1);
  acc.add_latency(5.0);
  acc.add_soft_timeout();
  acc.add_missed_deadline();
  const msg::LoopStatistics first = acc.sample(false);
  EXPECT_EQ(first.latency_max_us(), 5.0);
  EXPECT_EQ(first.soft_timeouts(), 1u);
  EXPECT_EQ(first.missed_deadlines(), 1u);
  acc.add_latency(7.0);
  acc.add_missed_deadline();
  acc.add_missed_deadline();
  const msg::LoopStatistics second = acc.sample(false);
  EXPECT_EQ(second.latency_p50_us(), 7.0);  // only this window's sample
  EXPECT_EQ(second.soft_timeouts(), 0u);    // and only its counts
  EXPECT_EQ(second.missed_deadlines(), 2u);
  const msg::LoopStatistics run = acc.sample(true);
  EXPECT_EQ(run.latency_p50_us(), 5.0);
  EXPECT_EQ(run.latency_max_us(), 7.0);
  EXPECT_EQ(run.soft_timeouts(), 1u);
  EXPECT_EQ(run.missed_deadlines(), 3u);
}

TEST(LoopStatisticsTest, JitterIsTheDistanceOfEachPeriodFromTheNominal) {
  LoopStatisticsAccumulator acc(10, 1, 2000.0);  // nominal 2 ms
  const Clock::time_point t0 = Clock::now();
  // Periods 2000, 2100, 1900, 2500 us: jitter 0, 100, 100, 500.
  acc.add_step(t0);
  acc.add_step(t0 + std::chrono::microseconds(2000));
  acc.add_step(t0 + std::chrono::microseconds(4100));
  acc.add_step(t0 + std::chrono::microseconds(6000));
  acc.add_step(t0 + std::chrono::microseconds(8500));
  const msg::LoopStatistics s = acc.sample(true);
  EXPECT_NEAR(s.jitter_p50_us(), 100.0, 1e-6);
  EXPECT_NEAR(s.jitter_p99_us(), 500.0, 1e-6);
  EXPECT_NEAR(s.jitter_max_us(), 500.0, 1e-6);
}

TEST(LoopStatisticsTest, NoJitterWithoutANominalPeriod) {
  LoopStatisticsAccumulator acc(10, 1);  // lockstep: no nominal period
  const Clock::time_point t0 = Clock::now();
  acc.add_step(t0);
  acc.add_step(t0 + std::chrono::microseconds(3000));
  EXPECT_EQ(acc.sample(true).jitter_max_us(), 0.0);
}

TEST(LoopStatisticsTest, StorageIsBoundedByTheReservation) {
  LoopStatisticsAccumulator acc(2, 1);  // room for 2 latencies: later ones are not stored
  for (int i = 0; i < 5; ++i) acc.add_latency(static_cast<double>(i));
  EXPECT_EQ(acc.sample(true).latency_max_us(), 1.0);
}

}  // namespace
}  // namespace armloop::plant
