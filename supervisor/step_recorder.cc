#include "supervisor/step_recorder.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "common/errors.h"
#include "plant_service/rejection_counts.h"
#include "run_contract/run_basics.h"
#include "supervisor/record_row.h"

namespace armloop::supervisor {

namespace {

// The spec with its joint count checked (the recorder's own message) and no torque limits meaning
// none on every joint.
RecorderSpec checked(RecorderSpec spec) {
  if (spec.joints < 1 || spec.joints > kMaxJoints) {
    throw ConfigError("step recorder: joints must be 1.." + std::to_string(kMaxJoints) + ", got " +
                      std::to_string(spec.joints));
  }
  if (spec.torque_limits.empty()) {
    spec.torque_limits.assign(static_cast<std::size_t>(spec.joints), std::nullopt);
  }
  return spec;
}

}  // namespace

StepRecorder::StepRecorder(const RecorderSpec& spec, contract::Reference reference,
                           RecordSink& sink)
    : spec_(checked(spec)),
      n_(spec_.joints),
      reference_(std::move(reference)),
      sink_(&sink),
      // Enough for the detection window after a step (held_at), never more than the run's steps.
      window_(std::min(std::max(spec.window, spec.loss_after_steps + 4), spec.steps + 1)),
      gate_(spec_.joints, spec_.run_id, spec_.torque_limits, true),
      blank_(joint_row(0, 0, 0, 0, 0, controller::kNoValue, controller::JointOutput{})) {
  if (n_ < 1 || n_ > kMaxJoints) {
    throw ConfigError("step recorder: joints must be 1.." + std::to_string(kMaxJoints) + ", got " +
                      std::to_string(n_));
  }
  if (reference_.joint_count() < n_) {
    throw ConfigError("step recorder: the reference has " +
                      std::to_string(reference_.joint_count()) + " joints, the record " +
                      std::to_string(n_));
  }
  const auto n = static_cast<std::size_t>(n_);
  const auto w = static_cast<std::size_t>(window_);
  // The window's samples, allocated once.
  steps_.resize(w);
  rows_.assign(w * n, blank_);
  last_command_steps_.resize(w * n);
  command_torques_.resize(w * n);
  guard_events_.assign(n, {0, 0});
}

void StepRecorder::make_room(std::uint64_t k) {
  while (k >= base_ + window_) hand_on();
}

void StepRecorder::take_state(const msg::PlantState& s) {
  if (released_ || s.run_id() != spec_.run_id || s.step() > spec_.steps) return;
  const std::uint64_t k = s.step();
  if (k < base_) return;  // handed on already
  make_room(k);
  StepSamples& st = steps_[ring(k)];
  st.has_state = true;
  newest_state_ = std::max<std::uint64_t>(newest_state_, k);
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
    // State k reports the torque the plant applied over step k − 1 (if that is still in flight).
    if (k > base_) rows_[slot(k - 1, j)].u = s.torque_prev()[u];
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
  // The count so far: the newest step's is the run's.
  const msg::StepDiagnostics& d = c.diagnostics();
  auto& [guard_step, guard_count] = guard_events_[static_cast<std::size_t>(j)];
  if (c.step() >= guard_step) {
    guard_step = c.step();
    guard_count = d.guard_events();
  }
  const std::uint64_t k = c.step();
  if (k < base_) return;  // its row was handed on already
  make_room(k);
  command_torques_[slot(k, j)] = c.torque();
  steps_[ring(k)].command_mask |= 1u << j;
  // What the controller computed for it (the record's columns).
  JointRow& row = rows_[slot(k, j)];
  row.q_hat = d.q_hat_next();
  row.e_m = d.model_error();
  row.e_u = d.command_error();
  row.sens_model = d.model_sensitivity();
  row.k1 = d.k1();
  row.k2 = d.k2();
  row.k3 = d.k3();
  row.adapt = d.adaptation_active();
}

void StepRecorder::take_statistics(const msg::LoopStatistics& s) {
  if (s.run_id() == spec_.run_id && s.participant() == "plant-run") run_stats_ = s;
}

// A joint the plant held is excused from commands (the record marks the gap with fault events).
std::uint64_t StepRecorder::advance() {
  if (released_) return recorded_;
  for (; recorded_ < end_step(); ++recorded_) {
    if (!step_complete(recorded_)) break;
  }
  // Hand on each complete step whose applied torque state k + 1 reported (or that the record's
  // end leaves out), and state N's events once it came.
  while (base_ <= spec_.steps) {
    if (base_ < end_step()) {
      if (!complete_in_window(base_) || !steps_[ring(base_ + 1)].has_state) break;
    } else if (base_ < spec_.steps || !steps_[ring(base_)].has_state) {
      break;  // diverged: finish() hands on the rest; or state N has not come
    }
    hand_on();
  }
  return recorded_;
}

// Joints whose commands of step k may be missing because the plant held them: a state within the
// detection window after k (those that arrived) reports the joint in safe hold.
std::uint32_t StepRecorder::held_at(std::uint64_t k) const {
  std::uint32_t held = 0;
  const std::uint64_t window = spec_.loss_after_steps + 2;
  std::uint64_t last = window < spec_.steps - k ? k + window : spec_.steps;
  if (last >= base_ + window_) last = base_ + window_ - 1;
  for (std::uint64_t s = k + 1; s <= last; ++s) {
    if (steps_[ring(s)].has_state) held |= steps_[ring(s)].safe_hold_mask;
  }
  return held;
}

bool StepRecorder::complete_in_window(std::uint64_t k) const {
  const std::uint32_t all = (1u << n_) - 1u;
  const StepSamples& s = steps_[ring(k)];
  if (!s.has_state) return false;
  if (s.command_mask == all) return true;
  return (s.command_mask | held_at(k)) == all;
}

bool StepRecorder::step_complete(std::uint64_t k) const {
  if (released_ || k >= spec_.steps) return false;
  if (k < base_) return k < recorded_;
  if (!in_window(k)) return false;
  return complete_in_window(k);
}

std::string StepRecorder::describe(std::uint64_t k, bool has_state,
                                   std::uint32_t command_mask) const {
  std::string what;
  if (!has_state) what = "state";
  for (int j = 0; j < n_; ++j) {
    if (!(command_mask & (1u << j))) {
      what += (what.empty() ? "" : ", ") + std::string("command of joint ") + std::to_string(j + 1);
    }
  }
  return what.empty() ? what : "step " + std::to_string(k) + ": " + what;
}

std::string StepRecorder::first_missing() const {
  if (released_) return "";
  if (first_lost_)
    return describe(first_lost_->step, first_lost_->has_state, first_lost_->command_mask);
  for (std::uint64_t k = base_; k < spec_.steps; ++k) {
    const bool seen = in_window(k);
    const std::string what =
        describe(k, seen && steps_[ring(k)].has_state, seen ? steps_[ring(k)].command_mask : 0u);
    if (!what.empty()) return what;
  }
  return final_state_ ? "none" : "the final state";
}

void StepRecorder::hand_on() {
  const std::uint64_t k = base_;
  StepSamples& s = steps_[ring(k)];
  // The plant's safe-hold transitions as record events (state k reports the torque of step
  // k − 1), in step order.
  if (k >= 1 && s.has_state) {
    const double t = static_cast<double>(k - 1) * spec_.dt;
    for (int j = 0; j < n_; ++j) {
      const std::uint32_t bit = 1u << j;
      const bool was_lost = prev_lost_ & bit, was_held = prev_hold_ & bit;
      const bool is_lost = s.lost_mask & bit, is_held = s.safe_hold_mask & bit;
      if (is_lost && !was_lost) {
        sink_->on_event({k - 1, t, kJointLostEvent,
                         static_cast<double>(last_command_steps_[slot(k, j)]), j + 1});
      } else if (is_held && !is_lost && (was_lost || !was_held)) {
        sink_->on_event({k - 1, t, kHandoverEvent, 0.0, j + 1});
      } else if (!is_held && was_held) {
        sink_->on_event({k - 1, t, kJointLiveEvent, 0.0, j + 1});
      }
    }
    prev_hold_ = s.safe_hold_mask;
    prev_lost_ = s.lost_mask;
  }
  if (k < end_step()) {
    const bool complete = complete_in_window(k);
    if (!complete) {
      ++samples_lost_;
      if (!first_lost_) first_lost_ = LostStep{k, s.has_state, s.command_mask};
    }
    if (s.has_state) {  // else nothing to show for this step
      const double t = static_cast<double>(k) * spec_.dt;
      JointVector q_d;
      reference_.position(t, q_d);  // as sample_reference() (controller_service/joint_inputs.h)
      const bool next_state = k + 1 < base_ + window_ && steps_[ring(k + 1)].has_state;
      for (int i = 0; i < n_; ++i) {
        JointRow& row = rows_[slot(k, i)];
        row.q_d = q_d[i];
        // No state k + 1 to report the applied torque: the command, limited as the plant would.
        if (!next_state && (s.command_mask & (1u << i))) {
          row.u = contract::limited_torque(spec_.torque_limits[static_cast<std::size_t>(i)],
                                           command_torques_[slot(k, i)]);
        }
      }
      sink_->on_step({k, t, s.payload_mass}, &rows_[slot(k, 0)], complete);
    }
  }
  // The slot is step k + window's now.
  s = StepSamples{};
  for (int i = 0; i < n_; ++i) {
    rows_[slot(k, i)] = blank_;
    last_command_steps_[slot(k, i)] = 0;
    command_torques_[slot(k, i)] = 0;
  }
  ++base_;
}

void StepRecorder::finish(bool stopped) {
  if (released_) throw std::logic_error("step recorder: the record was already finished");
  // Stopped: the steps before the newest state ran (state k is out once step k − 1 is done).
  if (stopped && !divergence_) stopped_end_ = std::min<std::uint64_t>(newest_state_, spec_.steps);
  advance();
  while (base_ <= spec_.steps) hand_on();
  released_ = true;
  RecordEnd end;
  end.steps_expected = spec_.steps;
  end.end_step = end_step();
  end.samples_lost = samples_lost_;
  end.divergence = divergence_;
  for (const auto& [step, count] : guard_events_) end.guard_events.push_back(count);
  if (run_stats_) end.rejected = plant::rejections_of(*run_stats_);
  sink_->on_end(end);
}

}  // namespace armloop::supervisor
