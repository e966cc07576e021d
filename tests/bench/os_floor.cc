// armloop-bench-os-floor: the operating system's floor under the free-run loop (issue 8). A bare
// periodic loop — absolute clock_nanosleep on CLOCK_MONOTONIC, nothing else — at the plant's rate
// and with its scheduling policy, measured by the plant's own definitions (common/percentile.h):
//   period  the time between consecutive wake-ups; jitter = |period − T|
//   missed  a wake-up later than T/2 after its target (the plant's missed deadline)
// Prints one JSON object. On these VMs even this loop misses some periods under SCHED_OTHER.
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/percentile.h"

namespace {

std::int64_t ns_of(const timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

timespec timespec_of(std::int64_t ns) {
  timespec t;
  t.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  t.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A bare absolute-clock_nanosleep loop: the OS floor of armloop's free-run jitter"};
  double rate_hz = 500.0, duration_s = 30.0;
  bool realtime = false;
  int priority = 80;
  app.add_option("--rate-hz", rate_hz, "Loop rate (the plant's: 1 / dt)")
      ->check(CLI::Range(1.0, 20000.0))
      ->capture_default_str();
  app.add_option("--duration-s", duration_s, "How long to run")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_flag("--realtime", realtime,
               "SCHED_FIFO at --priority and mlockall, as armloop's --realtime (needs the "
               "privilege; fails otherwise)");
  app.add_option("--priority", priority, "SCHED_FIFO priority")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (realtime) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      std::fprintf(stderr, "armloop-bench-os-floor: mlockall: %s\n", std::strerror(errno));
      return 1;
    }
    sched_param sp{};
    sp.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "armloop-bench-os-floor: SCHED_FIFO %d: %s\n", priority,
                   std::strerror(errno));
      return 1;
    }
  }
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz + 0.5);
  const auto steps = static_cast<std::size_t>(duration_s * rate_hz);
  std::vector<double> jitter_us, late_us, scratch;
  jitter_us.reserve(steps);
  late_us.reserve(steps);
  scratch.reserve(steps);
  std::uint64_t missed = 0;
  timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  std::int64_t target = ns_of(now);
  std::int64_t last_wake = -1;
  for (std::size_t k = 0; k < steps; ++k) {
    target += period_ns;
    const timespec t = timespec_of(target);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr);
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t wake = ns_of(now);
    const std::int64_t late = wake - target;
    if (late > period_ns / 2) ++missed;
    late_us.push_back(static_cast<double>(late) * 1e-3);
    if (last_wake >= 0) {
      jitter_us.push_back(std::abs(static_cast<double>(wake - last_wake - period_ns)) * 1e-3);
    }
    last_wake = wake;
  }
  const auto q = [&](const std::vector<double>& v, double p) {
    return armloop::nearest_rank(v.data(), v.data() + v.size(), p, scratch);
  };
  std::printf(
      "{\"rate_hz\": %.1f, \"duration_s\": %.1f, \"policy\": \"%s\", \"steps\": %zu, "
      "\"missed_deadlines\": %llu, "
      "\"jitter_us\": {\"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, \"max\": %.1f}, "
      "\"wakeup_late_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}}\n",
      rate_hz, duration_s, realtime ? "fifo" : "other", steps,
      static_cast<unsigned long long>(missed), q(jitter_us, 0.5), q(jitter_us, 0.99),
      q(jitter_us, 0.999), q(jitter_us, 1.0), q(late_us, 0.5), q(late_us, 0.99), q(late_us, 1.0));
  return 0;
}
