// The verdict of a run (docs/faults.md, "Verdicts"): what summary.json says of it and what its
// exit code is, judged from the record, the metrics and how the run ended — the same way for
// every mode (in-process, lockstep, free-run, containers). Pure.
//
//   ok                   nothing went wrong that the scenario does not allow, every expectation met
//   degraded             a joint lost (unscripted, or scripted and not allowed), commands refused,
//                        samples lost or deadlines missed beyond what the scenario allows
//   failed_expectations  a declared expectation missed (each miss named)
//   diverged             a state out of bounds stopped the run (joint, step and value named)
//   failed               the run ended before its last step (a process failed, a stall)
//   interrupted          stopped by the operator, or recovered after its supervisor was killed
//
// Precedence: diverged, interrupted, failed, degraded, failed_expectations, ok; every problem is
// listed whatever the status.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"
#include "supervisor/run_timing.h"

namespace armloop::supervisor {

enum class VerdictStatus { kOk, kDegraded, kFailedExpectations, kDiverged, kFailed, kInterrupted };

// "ok", "degraded", "failed_expectations", "diverged", "failed", "interrupted".
const char* verdict_name(VerdictStatus s);
// The process's exit code: 0 ok, 3 diverged, 1 otherwise.
int verdict_exit_code(VerdictStatus s);

// How the run ended, as its runner saw it.
struct RunEnd {
  std::string failure;       // why it ended before its last step; "" if it did not
  bool interrupted = false;  // stopped by the operator (or recovered after a kill)
  // The ownership handshake's findings (supervisor/joint_owners.h): writers that sent commands
  // for a joint they do not own, claims never accepted. Each makes the run degraded.
  std::vector<std::string> ownership;
};

// One declared expectation, checked.
struct ExpectationCheck {
  std::string name;  // the scenario field: "max_error_after_transient_rad", "settle_within_s"
  int joint = 0;     // 1-based; 0 for an event's
  int event = 0;     // 1-based scenario event; 0 for a joint's
  double limit = 0;
  std::optional<double> value;  // none: never settled (or not finite)
  bool met = false;
  std::string describe() const;  // "joint 1 max_error_after_transient_rad 0.0123 > 0.01"
};

struct Verdict {
  VerdictStatus status = VerdictStatus::kOk;
  std::vector<std::string> problems;  // why it is not ok, each with its joint, step or count
  std::vector<std::string> allowed;   // what happened that the scenario allows
  std::vector<ExpectationCheck> expectations;
  std::optional<plant::Divergence> divergence;

  // "ok", or "degraded: joint 1 lost at step 500 without a scripted fault; ..."
  std::string line() const;
};

Verdict judge_run(const RunConfig& cfg, const RunRecord& record, const RunMetrics& metrics,
                  const RunTiming& timing, const RunEnd& end);

}  // namespace armloop::supervisor
