#include "supervisor/step_recorder.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "common/errors.h"
#include "plant_service/rejection_counts.h"
#include "run_contract/run_basics.h"
#include "supervisor/record_row.h"

namespace armloop::supervisor {

StepRecorder::StepRecorder(const RecorderSpec& spec)
    : spec_(spec), n_(spec.joints), gate_(spec.joints, spec.run_id, spec.torque_limit, true) {
  if (n_ < 1 || n_ > kMaxJoints) {
    throw ConfigError("step recorder: joints must be 1.." + std::to_string(kMaxJoints) + ", got " +
                      std::to_string(n_));
  }
  const std::uint64_t steps = spec_.steps;
  const auto n = static_cast<std::size_t>(n_);
  // Every step's samples, allocated once: state 0..N (N carries the last torque).
  steps_.resize(steps + 1);
  rows_.assign(steps * n,
               joint_row(0, 0, 0, 0, 0, controller::kNoValue, controller::JointOutput{}));
  last_command_steps_.resize((steps + 1) * n);
  command_torques_.resize(steps * n);
  guard_events_.assign(n, {0, 0});
}

void StepRecorder::take_state(const msg::PlantState& s) {
  if (released_ || s.run_id() != spec_.run_id || s.step() > spec_.steps) return;
  const std::uint64_t k = s.step();
  StepSamples& st = steps_[k];
  st.has_state = true;
  st.payload_mass = s.payload_mass();
  st.safe_hold_mask = s.safe_hold_mask();
  st.lost_mask = s.lost_mask();
  if (k == spec_.steps) final_state_ = true;
  if (!divergence_ || k < divergence_->step) {
    if (const auto d = plant::find_divergence(spec_.divergence, n_, s.q_true().data(),
                                              s.qdot_true().data(), k)) {
      divergence_ = d;
    }
  }
  for (int j = 0; j < n_; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (k < spec_.steps) {
      JointRow& row = rows_[slot(k, j)];
      row.q = s.q_true()[u];
      row.qdot = s.qdot_true()[u];
      row.q_meas = s.q()[u];
      row.qdot_meas = s.qdot()[u];
    }
    // State k reports the torque the plant applied over step k − 1.
    if (k > 0) rows_[slot(k - 1, j)].u = s.torque_prev()[u];
    last_command_steps_[slot(k, j)] = s.last_command_step()[u];
    // A lost joint may pass to another writer (a restarted controller the handshake named).
    if (s.lost_mask() & (1u << j)) reassignable_ |= 1u << j;
  }
}

void StepRecorder::take_command(const msg::JointCommand& c, std::uint64_t writer_id) {
  if (released_) return;
  const int j = c.joint() - 1;
  if (c.step() >= spec_.steps) return;
  // The owner: the node hands over only the commands of the writer the ownership handshake named
  // (supervisor_endpoints.cc), so the first one for a joint, or the first after a state reported
  // it lost, is the owner's; the gate replays the rest of the plant's checks.
  // A refused command makes no one the owner.
  const bool claimable = j >= 0 && j < n_ && (!gate_.owner(j + 1) || (reassignable_ & (1u << j)));
  const std::optional<std::uint64_t> before = claimable ? gate_.owner(j + 1) : std::nullopt;
  if (claimable) gate_.assign(j + 1, writer_id);
  // The plant's gate (free-run, at the last step: any step so far, from the joint's owner).
  if (gate_.check(c.run_id(), c.joint(), c.step(), c.torque(), writer_id, spec_.steps) !=
      plant::Rejection::kNone) {
    if (claimable) before ? gate_.assign(j + 1, *before) : gate_.unassign(j + 1);
    return;
  }
  if (claimable) reassignable_ &= ~(1u << j);
  command_torques_[slot(c.step(), j)] = c.torque();
  steps_[c.step()].command_mask |= 1u << j;
  // What the controller computed for it (the record's columns).
  const msg::StepDiagnostics& d = c.diagnostics();
  JointRow& row = rows_[slot(c.step(), j)];
  row.q_hat = d.q_hat_next();
  row.e_m = d.model_error();
  row.e_u = d.command_error();
  row.sens_model = d.model_sensitivity();
  row.k1 = d.k1();
  row.k2 = d.k2();
  row.k3 = d.k3();
  row.adapt = d.adaptation_active();
  // The count so far: the newest step's is the run's.
  auto& [guard_step, guard_count] = guard_events_[static_cast<std::size_t>(j)];
  if (c.step() >= guard_step) {
    guard_step = c.step();
    guard_count = d.guard_events();
  }
}

void StepRecorder::take_statistics(const msg::LoopStatistics& s) {
  if (s.run_id() == spec_.run_id && s.participant() == "plant-run") run_stats_ = s;
}

// A joint the plant held is excused from commands (the record marks the gap with fault events).
std::uint64_t StepRecorder::advance() {
  for (; recorded_ < end_step(); ++recorded_) {
    if (!step_complete(recorded_)) break;
  }
  return recorded_;
}

// Joints whose commands of step k may be missing because the plant held them: a state within the
// detection window after k (those that arrived) reports the joint in safe hold.
std::uint32_t StepRecorder::held_at(std::uint64_t k) const {
  std::uint32_t held = 0;
  const std::uint64_t window = spec_.loss_after_steps + 2;
  const std::uint64_t last = window < spec_.steps - k ? k + window : spec_.steps;
  for (std::uint64_t s = k + 1; s <= last; ++s) {
    if (steps_[s].has_state) held |= steps_[s].safe_hold_mask;
  }
  return held;
}

bool StepRecorder::step_complete(std::uint64_t k) const {
  if (released_ || k >= spec_.steps) return false;
  const std::uint32_t all = (1u << n_) - 1u;
  const StepSamples& s = steps_[k];
  if (!s.has_state) return false;
  if (s.command_mask == all) return true;
  return (s.command_mask | held_at(k)) == all;
}

std::string StepRecorder::first_missing() const {
  if (released_) return "";
  for (std::uint64_t k = 0; k < spec_.steps; ++k) {
    const StepSamples& s = steps_[k];
    std::string what;
    if (!s.has_state) what = "state";
    for (int j = 0; j < n_; ++j) {
      if (!(s.command_mask & (1u << j))) {
        what +=
            (what.empty() ? "" : ", ") + std::string("command of joint ") + std::to_string(j + 1);
      }
    }
    if (!what.empty()) return "step " + std::to_string(k) + ": " + what;
  }
  return steps_[spec_.steps].has_state ? "none" : "the final state";
}

RunRecord StepRecorder::take_record(const contract::Reference& reference,
                                    std::vector<std::string> labels, std::vector<EventRow> events) {
  if (released_) throw std::logic_error("step recorder: the record was already taken");
  if (reference.joint_count() < n_) {
    throw ConfigError("step recorder: the reference has " +
                      std::to_string(reference.joint_count()) + " joints, the record " +
                      std::to_string(n_));
  }
  const std::uint64_t steps = end_step();
  RunRecord rec;
  rec.joint_count = n_;
  rec.steps_expected = spec_.steps;
  rec.divergence = divergence_;
  rec.steps.reserve(steps);
  rec.controller = std::move(labels);
  // The scenario's events that the run reached (a diverged run ends early), as in-process.
  for (EventRow& e : events) {
    if (e.step < steps) rec.events.push_back(std::move(e));
  }
  for (const auto& [step, count] : guard_events_) rec.guard_events.push_back(count);
  if (run_stats_) {
    const msg::LoopStatistics& s = *run_stats_;
    rec.rejected = plant::rejections_of(s);
  }
  JointVector q_d;
  add_fault_events(rec);
  std::size_t kept = 0;  // rows of steps with a state, compacted in place
  for (std::uint64_t k = 0; k < steps; ++k) {
    const StepSamples& s = steps_[k];
    if (!step_complete(k)) ++rec.samples_lost;
    if (!s.has_state) continue;  // nothing to show for this step
    const double t = static_cast<double>(k) * spec_.dt;
    reference.position(t, q_d);  // as sample_reference() (controller_service/joint_inputs.h) at k
    rec.steps.push_back({k, t, s.payload_mass});
    for (int i = 0; i < n_; ++i) {
      JointRow& row = rows_[slot(k, i)];
      row.q_d = q_d[i];
      // No state k + 1 to report the applied torque: the command, limited as the plant would.
      if (!steps_[k + 1].has_state && (s.command_mask & (1u << i))) {
        row.u = contract::limited_torque(spec_.torque_limit, command_torques_[slot(k, i)]);
      }
      if (kept != slot(k, i)) rows_[kept] = row;
      ++kept;
    }
  }
  rows_.resize(kept);
  rec.joints = std::move(rows_);
  // The record has what it needs: the run directory's writers need the room.
  released_ = true;
  std::vector<StepSamples>().swap(steps_);
  std::vector<JointRow>().swap(rows_);
  std::vector<std::uint32_t>().swap(last_command_steps_);
  std::vector<double>().swap(command_torques_);
  return rec;
}

// The plant's safe-hold transitions as record events (state k reports the torque of step k − 1),
// after the scenario's events, ordered by step.
void StepRecorder::add_fault_events(RunRecord& rec) const {
  std::uint32_t hold = 0, lost = 0;
  for (std::uint64_t k = 1; k <= spec_.steps; ++k) {
    const StepSamples& st = steps_[k];
    if (!st.has_state) continue;
    const double t = static_cast<double>(k - 1) * spec_.dt;
    for (int j = 0; j < n_; ++j) {
      const std::uint32_t bit = 1u << j;
      const bool was_lost = lost & bit, was_held = hold & bit;
      const bool is_lost = st.lost_mask & bit, is_held = st.safe_hold_mask & bit;
      if (is_lost && !was_lost) {
        rec.events.push_back({k - 1, t, kJointLostEvent,
                              static_cast<double>(last_command_steps_[slot(k, j)]), j + 1});
      } else if (is_held && !is_lost && (was_lost || !was_held)) {
        rec.events.push_back({k - 1, t, kHandoverEvent, 0.0, j + 1});
      } else if (!is_held && was_held) {
        rec.events.push_back({k - 1, t, kJointLiveEvent, 0.0, j + 1});
      }
    }
    hold = st.safe_hold_mask;
    lost = st.lost_mask;
  }
  std::stable_sort(rec.events.begin(), rec.events.end(),
                   [](const EventRow& a, const EventRow& b) { return a.step < b.step; });
}

}  // namespace armloop::supervisor
