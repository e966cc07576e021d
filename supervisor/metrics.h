// Metrics of a run, computed from its record alone (so in-process and distributed runs are judged
// the same way). Definitions in docs/method.md; summary.json carries them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "supervisor/run_config.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

struct JointMetrics {
  int joint = 0;         // 1-based
  double rms_error = 0;  // RMS of q - q_d over the run [rad]
  double max_abs_error = 0;
  double max_abs_error_after_transient = 0;  // t >= transient_s
  double final_abs_error = 0;                // last recorded step
  double max_abs_torque = 0;                 // [N·m]
  double torque_total_variation = 0;         // Σ |u(k) - u(k-1)| [N·m]
  double adaptation_active_fraction = 0;
  double gain_max_rel_change = 0;         // max_k,s |K_s(k) - K_s(0)| / |K_s(0)|
  std::optional<double> model_rms_error;  // RMS of q(k+1) - q̂(k+1|k); none without a model
  double persistence_rms_error = 0;       // RMS of q(k+1) - (q(k) + q̇(k) dt)
  std::optional<double> jacobian_sign_agreement;  // share of steps sign(∂q̂/∂u) = sign(∂q/∂u)
  std::uint64_t guard_events = 0;
};

struct EventMetrics {
  double t = 0;
  std::uint64_t step = 0;
  std::string kind;
  double value = 0;
  std::optional<double> settle_time_s;  // until every joint stays within the band; none: never
  bool left_band = false;  // some joint left the band after the event (else settle_time_s is 0)
};

struct RunMetrics {
  std::vector<JointMetrics> joints;
  std::vector<EventMetrics> events;
};

RunMetrics compute_metrics(const RunConfig& cfg, const RunRecord& record);

// The same metrics from the rows one at a time, in step order (a record streamed from its file:
// no row is kept). `events`: the record's (the fault events are skipped). compute_metrics is
// this over a RunRecord.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const RunConfig& cfg, int joints, const std::vector<EventRow>& events);
  // The next row: `joints` holds one JointRow per joint.
  void add(const StepRow& step, const JointRow* joints);
  RunMetrics finish(const std::vector<std::uint64_t>& guard_events) const;

 private:
  struct Joint {
    JointMetrics m;
    double sum_sq = 0, model_sq = 0, persist_sq = 0;
    std::size_t model_count = 0, persist_count = 0, sign_total = 0, sign_agree = 0, active = 0;
    JointRow first, prev;
  };
  // A scenario event's settling window: its rows up to the next scenario event's step.
  struct Window {
    EventRow event;
    std::size_t rows = 0;
    bool left = false, outside_last = false;  // some row outside the band; the newest one is
    std::uint64_t settled_step = 0;           // the first row's step after the last outside
  };

  double dt_, transient_s_, band_;
  std::vector<Joint> joints_;
  std::vector<Window> windows_;
  std::size_t steps_ = 0;
};

}  // namespace armloop::supervisor
