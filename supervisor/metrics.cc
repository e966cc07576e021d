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
  RunMetrics m;
  const int n = record.joint_count;
  const std::size_t steps = record.steps.size();
  const double dt = cfg.dt();
  for (int i = 0; i < n; ++i) {
    JointMetrics j;
    j.joint = i + 1;
    double sum_sq = 0, model_sq = 0, persist_sq = 0;
    std::size_t model_count = 0, persist_count = 0, sign_total = 0, sign_agree = 0, active = 0;
    for (std::size_t k = 0; k < steps; ++k) {
      const JointRow& r = record.at(k, i);
      const double e = r.q - r.q_d;
      sum_sq += e * e;
      j.max_abs_error = std::max(j.max_abs_error, std::abs(e));
      if (record.steps[k].t >= cfg.transient_s - 1e-12) {
        j.max_abs_error_after_transient = std::max(j.max_abs_error_after_transient, std::abs(e));
      }
      j.max_abs_torque = std::max(j.max_abs_torque, std::abs(r.u));
      if (k > 0) j.torque_total_variation += std::abs(r.u - record.at(k - 1, i).u);
      if (r.adapt) ++active;
      const JointRow& first = record.at(0, i);
      for (const auto& [now, initial] :
           {std::pair{r.k1, first.k1}, std::pair{r.k2, first.k2}, std::pair{r.k3, first.k3}}) {
        if (std::isfinite(now) && std::isfinite(initial) && initial != 0.0) {
          j.gain_max_rel_change =
              std::max(j.gain_max_rel_change, std::abs(now - initial) / std::abs(initial));
        }
      }
      if (k + 1 < steps) {
        const JointRow& next = record.at(k + 1, i);
        // Predictions are judged against what the controller will see next (measured q).
        if (std::isfinite(r.q_hat)) {
          const double d = next.q_meas - r.q_hat;
          model_sq += d * d;
          ++model_count;
        }
        const double p = next.q_meas - (r.q_meas + r.qdot_meas * dt);
        persist_sq += p * p;
        ++persist_count;
      }
      if (std::isfinite(r.sens_model) && std::isfinite(r.sens_true) && r.sens_true != 0.0) {
        ++sign_total;
        if ((r.sens_model > 0) == (r.sens_true > 0) && r.sens_model != 0.0) ++sign_agree;
      }
    }
    j.rms_error = rms(sum_sq, steps);
    j.final_abs_error =
        steps ? std::abs(record.at(steps - 1, i).q - record.at(steps - 1, i).q_d) : 0;
    j.adaptation_active_fraction =
        steps ? static_cast<double>(active) / static_cast<double>(steps) : 0;
    if (model_count > 0) j.model_rms_error = rms(model_sq, model_count);
    j.persistence_rms_error = rms(persist_sq, persist_count);
    if (sign_total > 0) {
      j.jacobian_sign_agreement = static_cast<double>(sign_agree) / static_cast<double>(sign_total);
    }
    if (static_cast<std::size_t>(i) < record.guard_events.size()) {
      j.guard_events = record.guard_events[static_cast<std::size_t>(i)];
    }
    m.joints.push_back(j);
  }

  // Settle time of each scenario event (the fault events, joint_lost/handover/joint_live, are
  // reported in summary.json faults[] and neither get one nor cut another's window): from the
  // event until every joint's |error| stays within the band up to the next scenario event (or
  // the end). None if the errors are still outside the band at that point. Rows are found by
  // step: a distributed run that ended early may lack steps.
  std::vector<const EventRow*> scenario_events;
  for (const EventRow& ev : record.events) {
    if (!is_fault_event(ev.kind)) scenario_events.push_back(&ev);
  }
  const auto row_at = [&](std::uint64_t step) {  // the first row at or after `step`
    return static_cast<std::size_t>(
        std::lower_bound(record.steps.begin(), record.steps.end(), step,
                         [](const StepRow& r, std::uint64_t s) { return r.step < s; }) -
        record.steps.begin());
  };
  for (std::size_t e = 0; e < scenario_events.size(); ++e) {
    const EventRow& ev = *scenario_events[e];
    EventMetrics em{ev.t, ev.step, ev.kind, ev.value, std::nullopt, false};
    const std::size_t begin = row_at(ev.step);
    const std::size_t end =
        e + 1 < scenario_events.size() ? row_at(scenario_events[e + 1]->step) : steps;
    std::optional<std::size_t> last_outside;
    for (std::size_t k = begin; k < end; ++k) {
      for (int i = 0; i < n; ++i) {
        const JointRow& r = record.at(k, i);
        if (std::abs(r.q - r.q_d) > cfg.settle_band_rad) last_outside = k;
      }
    }
    em.left_band = last_outside.has_value();
    if (begin >= end) {
      // The record ends before the event (a run stopped early): it never came to settle.
    } else if (!last_outside) {
      em.settle_time_s = 0.0;
    } else if (*last_outside + 1 < end) {
      em.settle_time_s = static_cast<double>(record.steps[*last_outside + 1].step - ev.step) * dt;
    }
    m.events.push_back(em);
  }
  return m;
}

}  // namespace armloop::supervisor
