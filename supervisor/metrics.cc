#include "supervisor/metrics.h"

#include <algorithm>
#include <cmath>

#include "supervisor/fault_report.h"

namespace armloop::supervisor {
namespace {

double rms(double sum_sq, std::size_t count) {
  return count == 0 ? 0.0 : std::sqrt(sum_sq / static_cast<double>(count));
}

}  // namespace

RunMetrics compute_metrics(const RunConfig& cfg, const RunRecord& record) {
  MetricsAccumulator acc(cfg, record.joint_count, record.events);
  const auto n = static_cast<std::size_t>(record.joint_count);
  for (std::size_t k = 0; k < record.steps.size(); ++k)
    acc.add(record.steps[k], &record.joints[k * n]);
  return acc.finish(record.guard_events);
}

MetricsAccumulator::MetricsAccumulator(const RunConfig& cfg, int joints,
                                       const std::vector<EventRow>& events)
    : dt_(cfg.dt()), transient_s_(cfg.transient_s), band_(cfg.settle_band_rad) {
  joints_.resize(static_cast<std::size_t>(joints));
  for (int i = 0; i < joints; ++i) joints_[static_cast<std::size_t>(i)].m.joint = i + 1;
  // Settle time of each scenario event (the fault events, joint_lost/handover/joint_live, are
  // reported in summary.json faults[] and neither get one nor cut another's window): from the
  // event until every joint's |error| stays within the band up to the next scenario event (or
  // the end). None if the errors are still outside the band at that point. Rows are found by
  // step: a distributed run that ended early may lack steps.
  for (const EventRow& ev : events) {
    if (!is_fault_event(ev.kind)) windows_.push_back({ev});
  }
}

void MetricsAccumulator::add(const StepRow& step, const JointRow* rows) {
  const bool after_transient = step.t >= transient_s_ - 1e-12;
  bool outside = false;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    Joint& jt = joints_[i];
    JointMetrics& j = jt.m;
    const JointRow& r = rows[i];
    if (steps_ == 0) jt.first = r;
    const double e = r.q - r.q_d;
    if (std::abs(e) > band_) outside = true;
    jt.sum_sq += e * e;
    j.max_abs_error = std::max(j.max_abs_error, std::abs(e));
    if (after_transient) {
      j.max_abs_error_after_transient = std::max(j.max_abs_error_after_transient, std::abs(e));
    }
    j.max_abs_torque = std::max(j.max_abs_torque, std::abs(r.u));
    if (steps_ > 0) j.torque_total_variation += std::abs(r.u - jt.prev.u);
    if (r.adapt) ++jt.active;
    const JointRow& first = jt.first;
    for (const auto& [now, initial] :
         {std::pair{r.k1, first.k1}, std::pair{r.k2, first.k2}, std::pair{r.k3, first.k3}}) {
      if (std::isfinite(now) && std::isfinite(initial) && initial != 0.0) {
        j.gain_max_rel_change =
            std::max(j.gain_max_rel_change, std::abs(now - initial) / std::abs(initial));
      }
    }
    if (steps_ > 0) {
      const JointRow& p = jt.prev;
      // Predictions are judged against what the controller will see next (measured q).
      if (std::isfinite(p.q_hat)) {
        const double d = r.q_meas - p.q_hat;
        jt.model_sq += d * d;
        ++jt.model_count;
      }
      const double ps = r.q_meas - (p.q_meas + p.qdot_meas * dt_);
      jt.persist_sq += ps * ps;
      ++jt.persist_count;
    }
    if (std::isfinite(r.sens_model) && std::isfinite(r.sens_true) && r.sens_true != 0.0) {
      ++jt.sign_total;
      if ((r.sens_model > 0) == (r.sens_true > 0) && r.sens_model != 0.0) ++jt.sign_agree;
    }
    j.final_abs_error = std::abs(e);
    jt.prev = r;
  }
  // The row belongs to the newest scenario event at or before its step (those of the same step
  // before it have no rows).
  Window* w = nullptr;
  for (Window& x : windows_) {
    if (x.event.step <= step.step) w = &x;
  }
  if (w != nullptr) {
    ++w->rows;
    if (outside) {
      w->left = true;
      w->outside_last = true;
    } else if (w->outside_last) {
      w->outside_last = false;
      w->settled_step = step.step;
    }
  }
  ++steps_;
}

RunMetrics MetricsAccumulator::finish(const std::vector<std::uint64_t>& guard_events) const {
  RunMetrics m;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& jt = joints_[i];
    JointMetrics j = jt.m;
    j.rms_error = rms(jt.sum_sq, steps_);
    if (steps_ == 0) j.final_abs_error = 0;
    j.adaptation_active_fraction =
        steps_ ? static_cast<double>(jt.active) / static_cast<double>(steps_) : 0;
    if (jt.model_count > 0) j.model_rms_error = rms(jt.model_sq, jt.model_count);
    j.persistence_rms_error = rms(jt.persist_sq, jt.persist_count);
    if (jt.sign_total > 0) {
      j.jacobian_sign_agreement =
          static_cast<double>(jt.sign_agree) / static_cast<double>(jt.sign_total);
    }
    if (i < guard_events.size()) j.guard_events = guard_events[i];
    m.joints.push_back(j);
  }
  for (const Window& w : windows_) {
    const EventRow& ev = w.event;
    EventMetrics em{ev.t, ev.step, ev.kind, ev.value, std::nullopt, w.left};
    if (w.rows == 0) {
      // The record ends before the event (a run stopped early): it never came to settle.
    } else if (!w.left) {
      em.settle_time_s = 0.0;
    } else if (!w.outside_last) {
      em.settle_time_s = static_cast<double>(w.settled_step - ev.step) * dt_;
    }
    m.events.push_back(em);
  }
  return m;
}

}  // namespace armloop::supervisor
