#include "supervisor/verdict.h"

#include <spdlog/fmt/fmt.h>

#include <cmath>

#include "supervisor/fault_report.h"

namespace armloop::supervisor {
namespace {

// A metric against its bound: a non-finite value never meets one.
ExpectationCheck check(std::string name, int joint, int event, double limit,
                       std::optional<double> value) {
  ExpectationCheck c{std::move(name), joint, event, limit, value, false};
  if (c.value && !std::isfinite(*c.value)) c.value.reset();
  c.met = c.value.has_value() && *c.value <= limit;
  return c;
}

std::vector<ExpectationCheck> check_expectations(const RunConfig& cfg, const RunMetrics& m) {
  std::vector<ExpectationCheck> out;
  for (const JointMetrics& j : m.joints) {
    const auto i = static_cast<std::size_t>(j.joint - 1);
    if (i >= cfg.expect.joints.size()) continue;
    const JointExpectation& x = cfg.expect.joints[i];
    const auto add = [&](const char* name, const std::optional<double>& limit, double value) {
      if (limit) out.push_back(check(name, j.joint, 0, *limit, value));
    };
    add("max_error_after_transient_rad", x.max_error_after_transient_rad,
        j.max_abs_error_after_transient);
    add("rms_error_rad", x.rms_error_rad, j.rms_error);
    add("max_abs_torque_nm", x.max_abs_torque_nm, j.max_abs_torque);
    add("torque_total_variation_nm", x.torque_total_variation_nm, j.torque_total_variation);
  }
  // The metrics' events are the scenario's, in time order; a run that ended early may lack the
  // last ones: those are missed.
  for (std::size_t e = 0; e < cfg.expect.settle_within_s.size(); ++e) {
    const std::optional<double> settle =
        e < m.events.size() ? m.events[e].settle_time_s : std::nullopt;
    out.push_back(check("settle_within_s", 0, static_cast<int>(e + 1),
                        cfg.expect.settle_within_s[e], settle));
  }
  return out;
}

std::string fault_line(const FaultEntry& f) {
  return fmt::format("joint {} lost at step {}{}, {}", f.joint, f.lost_step,
                     f.scripted ? " (scripted fault)" : " without a scripted fault",
                     f.live_step ? "back at step " + std::to_string(*f.live_step)
                                 : std::string("not back by the end"));
}

}  // namespace

const char* verdict_name(VerdictStatus s) {
  switch (s) {
    case VerdictStatus::kOk:
      return "ok";
    case VerdictStatus::kDegraded:
      return "degraded";
    case VerdictStatus::kFailedExpectations:
      return "failed_expectations";
    case VerdictStatus::kDiverged:
      return "diverged";
    case VerdictStatus::kFailed:
      return "failed";
    case VerdictStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

int verdict_exit_code(VerdictStatus s) {
  switch (s) {
    case VerdictStatus::kOk:
      return 0;
    case VerdictStatus::kDiverged:
      return 3;
    default:
      return 1;
  }
}

std::string ExpectationCheck::describe() const {
  const std::string who =
      joint > 0 ? fmt::format("joint {}", joint) : fmt::format("event {}", event);
  if (!value) return fmt::format("{} {}: never (bound {:g})", who, name, limit);
  return fmt::format("{} {} {:.4g} {} {:g}", who, name, *value, met ? "<=" : ">", limit);
}

std::string Verdict::line() const {
  std::string s = verdict_name(status);
  for (std::size_t i = 0; i < problems.size(); ++i) s += (i == 0 ? ": " : "; ") + problems[i];
  return s;
}

Verdict judge_run(const RunConfig& cfg, const RunRecord& record, const RunMetrics& metrics,
                  const RunTiming& timing, const RunEnd& end) {
  Verdict v;
  bool degraded = false;
  const Expectations& x = cfg.expect;
  if (record.divergence) {
    v.divergence = record.divergence;
    v.problems.push_back("diverged: " + record.divergence->describe(cfg.plant.divergence));
  }
  if (!end.failure.empty()) v.problems.push_back(end.failure);

  for (const FaultEntry& f : fault_entries(cfg, record)) {
    if (f.scripted && x.allow_scripted_loss) {
      v.allowed.push_back(fault_line(f));
    } else {
      v.problems.push_back(fault_line(f) +
                           (f.scripted ? " (expect.allow_scripted_loss is not set)" : ""));
      degraded = true;
    }
  }
  if (record.samples_lost > x.allowed_samples_lost) {
    v.problems.push_back(fmt::format("{} steps lost by the recorder (allowed {})",
                                     record.samples_lost, x.allowed_samples_lost));
    degraded = true;
  } else if (record.samples_lost > 0) {
    v.allowed.push_back(fmt::format("{} steps lost by the recorder", record.samples_lost));
  }
  // Refused commands, but stale ones: a command that came after its step (free-run timing, a
  // rejoining controller's resend) is the loop's lateness, which the deadlines judge.
  std::uint64_t refused = 0;
  std::string reasons;
  for (const auto& [reason, count] : record.rejected) {
    if (reason == "stale" || count == 0) continue;
    refused += count;
    reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", reason, count);
  }
  if (refused > 0) {
    const std::string what = fmt::format("the plant refused {} commands ({})", refused, reasons);
    if (x.allow_refused_commands) {
      v.allowed.push_back(what);
    } else {
      v.problems.push_back(what);
      degraded = true;
    }
  }
  // Another writer for an owned joint, a claim never accepted: never excused (a second voice
  // for a joint is what ownership is there to catch), whatever allow_refused_commands says.
  for (const std::string& o : end.ownership) {
    v.problems.push_back(o);
    degraded = true;
  }
  if (timing.loop && record.steps_recorded() > 0) {
    const double share =
        static_cast<double>(timing.loop->missed_deadlines) / static_cast<double>(cfg.steps);
    if (share > x.max_missed_deadline_share) {
      v.problems.push_back(fmt::format("{} missed deadlines in {} steps ({:.2f}% > {:.2f}%)",
                                       timing.loop->missed_deadlines, cfg.steps, 100.0 * share,
                                       100.0 * x.max_missed_deadline_share));
      degraded = true;
    }
  }

  v.expectations = check_expectations(cfg, metrics);
  bool missed = false;
  for (const ExpectationCheck& c : v.expectations) {
    if (c.met) continue;
    missed = true;
    v.problems.push_back("expected " + c.describe());
  }

  if (record.divergence) {
    v.status = VerdictStatus::kDiverged;
  } else if (end.interrupted) {
    v.status = VerdictStatus::kInterrupted;
  } else if (!end.failure.empty()) {
    v.status = VerdictStatus::kFailed;
  } else if (degraded) {
    v.status = VerdictStatus::kDegraded;
  } else if (missed) {
    v.status = VerdictStatus::kFailedExpectations;
  }
  return v;
}

}  // namespace armloop::supervisor
