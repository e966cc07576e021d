#include "supervisor/run_finish.h"

#include <spdlog/spdlog.h>

#include "supervisor/fault_report.h"
#include "supervisor/run_report.h"

namespace armloop::supervisor {

Verdict finish_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                   const RunRecord& record, const RunTiming& timing, const RunEnd& end,
                   bool figures, const std::function<void(const std::string& dir)>& save_weights,
                   bool print) {
  const RunMetrics metrics = compute_metrics(cfg, record);
  const Verdict verdict = judge_run(cfg, record, metrics, timing, end);
  write_run(dir, cfg, mode, record, metrics, timing, verdict);
  save_weights(dir);
  if (figures) draw_figures(dir);
  if (print) print_summary(cfg, record.steps.size(), metrics, timing, verdict, dir);
  return verdict;
}

Verdict finish_streamed_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                            const RunTiming& timing,
                            const std::function<RunEnd(const RecordFile& file)>& end_of,
                            bool figures,
                            const std::function<void(const std::string& dir)>& save_weights,
                            RunRecord& record) {
  StreamedRecord s = stream_run_record(dir, cfg);
  const RunEnd end = end_of(s.file);
  record = std::move(s.file.record);
  const Verdict verdict = judge_run(cfg, record, s.metrics, timing, end);
  write_run(dir, cfg, mode, record, s.metrics, timing, verdict, RecordFiles::kStreamed);
  save_weights(dir);
  if (figures) draw_figures(dir);
  print_summary(cfg, record.steps_recorded(), s.metrics, timing, verdict, dir);
  return verdict;
}

void report_faults(const RunConfig& cfg, const RunRecord& record) {
  for (const FaultEntry& e : fault_entries(cfg, record)) {
    spdlog::warn(
        "supervisor: joint {} lost at step {} ({} periods after its newest command), "
        "back at step {}, hand-over torque step {}{}",
        e.joint, e.lost_step, e.detect_periods(),
        e.live_step ? std::to_string(*e.live_step) : std::string("never"),
        e.handover_jump ? fmt::format("{:.3g} N·m", *e.handover_jump) : std::string("unknown"),
        e.scripted ? "" : " (not scripted)");
  }
}

LoopTiming loop_timing(const msg::LoopStatistics& s) {
  LoopTiming l;
  l.latency_p50_us = s.latency_p50_us();
  l.latency_p99_us = s.latency_p99_us();
  l.latency_p999_us = s.latency_p999_us();
  l.latency_max_us = s.latency_max_us();
  l.jitter_p50_us = s.jitter_p50_us();
  l.jitter_p99_us = s.jitter_p99_us();
  l.jitter_p999_us = s.jitter_p999_us();
  l.jitter_max_us = s.jitter_max_us();
  l.period_mean_us = s.period_mean_us();
  l.period_stddev_us = s.period_stddev_us();
  l.period_max_us = s.period_max_us();
  l.missed_deadlines = s.missed_deadlines();
  l.soft_timeouts = s.soft_timeouts();
  l.max_command_age_steps = s.max_command_age();
  return l;
}

}  // namespace armloop::supervisor
