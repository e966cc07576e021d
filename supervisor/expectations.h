// What a run must reach, and what it may go through without being degraded: the scenario's
// `expect` (idl/scenario.proto, Expectations), resolved once with the rest of the run's
// configuration. supervisor/verdict.h judges a run against it (docs/faults.md, "Verdicts").
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace armloop::supervisor {

// One joint's bounds on its metrics (supervisor/metrics.h); none: no bound.
struct JointExpectation {
  std::optional<double> max_error_after_transient_rad;
  std::optional<double> rms_error_rad;
  std::optional<double> max_abs_torque_nm;
  std::optional<double> torque_total_variation_nm;
};

struct Expectations {
  std::vector<JointExpectation> joints;  // one per joint (0-based)
  std::vector<double> settle_within_s;   // per scenario event, in time order; empty: no bound
  bool allow_scripted_loss = false;      // a joint lost to a scripted fault leaves the run ok
  std::uint64_t allowed_samples_lost = 0;
  double max_missed_deadline_share = 0.05;  // free-run overruns / steps
  bool allow_refused_commands = false;      // commands the plant refused leave the run ok
};

}  // namespace armloop::supervisor
