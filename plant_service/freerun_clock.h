// Free-run's period on the monotonic clock: absolute deadlines k·dt from the start (no drift, as
// the OS floor's loop; armloop-bench-os-floor), and whether a wake-up came so late that the step
// counts as a missed deadline (more than half a period). Pure arithmetic: the node reads the
// clock and sleeps.
#pragma once

#include <time.h>

#include <chrono>
#include <cstdint>

namespace armloop::plant {

class FreeRunClock {
 public:
  explicit FreeRunClock(std::chrono::nanoseconds period) : period_ns_(period.count()) {}

  void start(const timespec& now) { next_ = now; }
  // The end of the current period: the next deadline, one period after the previous one.
  const timespec& next_deadline() {
    next_.tv_nsec += static_cast<long>(period_ns_);
    while (next_.tv_nsec >= 1000000000L) {
      next_.tv_nsec -= 1000000000L;
      ++next_.tv_sec;
    }
    return next_;
  }
  // Woken at `now` for the deadline last returned: later than half a period?
  bool missed(const timespec& now) const {
    const std::int64_t late_ns =
        (now.tv_sec - next_.tv_sec) * 1000000000LL + (now.tv_nsec - next_.tv_nsec);
    return late_ns > period_ns_ / 2;
  }

 private:
  std::int64_t period_ns_;
  timespec next_{};
};

}  // namespace armloop::plant
