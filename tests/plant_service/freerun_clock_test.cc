// Free-run's absolute deadlines: no drift over many periods, the second's carry, a late wake-up.
#include "plant_service/freerun_clock.h"

#include <gtest/gtest.h>

namespace armloop::plant {
namespace {

TEST(FreeRunClockTest, DeadlinesAreWholePeriodsFromTheStart) {
  FreeRunClock clock(std::chrono::microseconds(2000));
  clock.start({10, 999'000'000});
  const timespec first = clock.next_deadline();
  EXPECT_EQ(first.tv_sec, 11);
  EXPECT_EQ(first.tv_nsec, 1'000'000);
  timespec last{};
  for (int k = 1; k < 500; ++k) last = clock.next_deadline();
  EXPECT_EQ(last.tv_sec, 11);  // 500 periods of 2 ms: exactly one second after the start
  EXPECT_EQ(last.tv_nsec, 999'000'000);
}

TEST(FreeRunClockTest, AWakeUpMoreThanHalfAPeriodLateIsAMissedDeadline) {
  FreeRunClock clock(std::chrono::microseconds(2000));
  clock.start({5, 0});
  clock.next_deadline();  // 5.002 s
  EXPECT_FALSE(clock.missed({5, 2'000'000}));
  EXPECT_FALSE(clock.missed({5, 3'000'000}));  // exactly half a period: on time
  EXPECT_TRUE(clock.missed({5, 3'000'001}));
  EXPECT_TRUE(clock.missed({6, 0}));
}

}  // namespace
}  // namespace armloop::plant
