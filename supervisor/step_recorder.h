// The supervisor's recorder: the samples of a distributed run in, its record's rows out
// (docs/architecture.md: pure core, thin edges; the sync contract). Pure and deterministic: no
// DDS entities, no threads, no I/O; the supervisor node takes the samples from its readers and
// hands each one here (a command with the id of the writer that sent it), in the order taken.
//
// It owns:
//   - the record's rows, filled from the samples as they arrive: state k gives row k's q, q̇ (true)
//     and q_meas, q̇_meas and row k − 1's applied torque u (torque_prev); command k gives row k's
//     diagnostics (StepDiagnostics). Nothing is kept twice (docs/performance.md: footprint);
//   - the plant's command gate (plant_service/command_gate.h), replayed so that the record holds
//     what the plant could apply: the joint owner's commands only (the node hands over only the
//     owners' commands: the ownership handshake), a joint passing to its next writer once a state
//     reports it lost;
//   - which steps are complete (state k and every joint's command k), and which commands are
//     excused because the plant held the joint (a state within loss_after_steps + 2 after k
//     reports it in safe hold);
//   - where the run diverged: the first state out of the divergence bounds (checked as the plant
//     and the in-process runner check it), after which the plant stopped: the record ends before
//     it;
//   - the fault events from the states' masks (joint_lost, handover, joint_live, at the step
//     whose torque they first shape, k − 1 for state k) and samples_lost (steps 0..N−1 that are
//     not complete).
// It streams: each step's row goes to a RecordSink (record_sink.h) once the step is complete and
// the next state reported its applied torque, in step order; the fault events as they are found;
// the record's end from finish(). It keeps only a window of steps in flight (a ring of
// RecorderSpec::window steps, allocated once in the constructor), so its memory does not depend
// on the run's length: a sample for a step beyond the window moves it on, handing the oldest
// steps on as they are (an incomplete one counts in samples_lost), and a sample for a step
// already handed on is ignored. take_state, take_command, take_statistics and advance never
// allocate (the sink may). Samples taken after finish() are ignored.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "idl/armloop.h"
#include "plant_service/command_gate.h"
#include "plant_service/divergence.h"
#include "run_contract/reference.h"
#include "supervisor/record_sink.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

struct RecorderSpec {
  std::uint64_t steps = 0;             // N: states 0..N, commands 0..N−1
  int joints = 0;                      // n, 1..kMaxJoints
  double dt = 0.002;                   // [s]
  std::uint64_t loss_after_steps = 3;  // SafeHoldParams::loss_after_steps (the detection window)
  std::vector<std::optional<double>> torque_limits;  // the scenario's, per joint [N·m]
  std::uint64_t run_id = 0;                          // samples of other runs are ignored
  plant::DivergenceBounds divergence;                // the plant's (PlantConfig::divergence)
  // Steps in flight: how far the newest sample may run ahead of the oldest step not yet handed on
  // (at least loss_after_steps + 4; at most N + 1 are allocated). 2048 steps: 4 s at 500 Hz.
  std::uint64_t window = 2048;
};

class StepRecorder {
 public:
  // Rows go to `sink` (which must outlive the recorder) with q_d from `reference` at t = k dt.
  // Throws ConfigError if joints is not 1..kMaxJoints or the reference has fewer joints.
  StepRecorder(const RecorderSpec& spec, contract::Reference reference, RecordSink& sink);

  // A PlantState: ignored if of another run or past step N. The newest sample of a step wins.
  void take_state(const msg::PlantState& s);
  // A JointCommand through the plant's gate (`writer_id`: the id of the writer that sent it):
  // ignored if for step N or later or refused; its diagnostics go into the row.
  void take_command(const msg::JointCommand& c, std::uint64_t writer_id);
  // Keeps this run's "plant-run" LoopStatistics (the plant's whole-run statistics); the newest
  // wins.
  void take_statistics(const msg::LoopStatistics& s);

  // Advances over the steps that are complete, handing on each whose next state is in (and state
  // N's events): returns recorded().
  std::uint64_t advance();
  std::uint64_t recorded() const { return recorded_; }  // steps 0..recorded()−1 are complete
  std::uint64_t handed_on() const { return base_; }     // steps 0..handed_on()−1 went to the sink
  bool has_final_state() const { return final_state_; }  // state N arrived
  // The first state out of the divergence bounds, if any arrived.
  const std::optional<plant::Divergence>& divergence() const { return divergence_; }
  // The steps the record holds: N, or up to the diverged state's, or (a run stopped on request)
  // up to the newest state that arrived.
  std::uint64_t end_step() const {
    return divergence_ ? divergence_->step : stopped_end_ ? *stopped_end_ : spec_.steps;
  }
  // Every step of the record is complete: up to the diverged state, or every step and state N.
  bool finished() const {
    return divergence_ ? recorded_ >= divergence_->step : recorded_ >= spec_.steps && final_state_;
  }
  // State k and every joint's command k arrived, or the plant held the joints without one. Known
  // for the steps in the window and those before recorded(); false otherwise (k >= N, a step
  // handed on incomplete or after it, and after finish).
  bool step_complete(std::uint64_t k) const;
  // "step k: state, command of joint 2" for the first incomplete step, else "the final state" or
  // "none" ("" after finish).
  std::string first_missing() const;
  const std::optional<msg::LoopStatistics>& run_statistics() const { return run_stats_; }

  // Hands every step not yet handed on to the sink as it is (steps without a state are left out;
  // where no state k + 1 reports the applied torque, u is the command limited as the plant
  // would), then the record's end (samples_lost, guard events, refused commands, divergence).
  // Once; throws std::logic_error after that. The record ends before a diverged state; with
  // `stopped` (the run was stopped on request) at the newest state that arrived: the steps after
  // it never ran, and are not lost (a Ctrl-C at step 911 of 20 000 counted 19 089 lost).
  void finish(bool stopped = false);

 private:
  // What arrived for step k, beside its rows.
  struct StepSamples {
    bool has_state = false;
    double payload_mass = 0;                          // PlantState.payload_mass [kg]
    std::uint32_t safe_hold_mask = 0, lost_mask = 0;  // PlantState's, as of state k
    std::uint32_t command_mask = 0;                   // bit j: joint j+1's command arrived
  };
  // The first step handed on incomplete (first_missing names it).
  struct LostStep {
    std::uint64_t step = 0;
    bool has_state = false;
    std::uint32_t command_mask = 0;
  };

  std::size_t ring(std::uint64_t k) const { return static_cast<std::size_t>(k % window_); }
  // Index of joint j (0-based) at step k in the ring's per-joint arrays.
  std::size_t slot(std::uint64_t k, int j) const {
    return ring(k) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j);
  }
  bool in_window(std::uint64_t k) const { return k >= base_ && k < base_ + window_; }
  // Hands on the oldest steps until step k fits in the window.
  void make_room(std::uint64_t k);
  // Hands step base_ on (its row if it has a state and is before end_step(), state base_'s fault
  // events) and frees its slot.
  void hand_on();
  bool complete_in_window(std::uint64_t k) const;
  std::uint32_t held_at(std::uint64_t k) const;
  std::string describe(std::uint64_t k, bool has_state, std::uint32_t command_mask) const;

  RecorderSpec spec_;
  int n_;
  contract::Reference reference_;
  RecordSink* sink_;
  std::uint64_t window_;
  plant::CommandGate gate_;
  std::vector<StepSamples> steps_;                 // window_ steps
  std::vector<JointRow> rows_;                     // window_ x n, step-major: the rows in flight
  std::vector<std::uint32_t> last_command_steps_;  // window_ x n: PlantState.last_command_step
  std::vector<double> command_torques_;            // window_ x n: the commanded torque [N·m]
  JointRow blank_;                                 // a row before any sample
  // Per joint: the step of the newest diagnostics taken, and its guard-event count.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> guard_events_;
  std::optional<msg::LoopStatistics> run_stats_;
  std::optional<plant::Divergence> divergence_;  // the earliest state out of bounds
  std::uint64_t recorded_ = 0;                   // steps 0..recorded_−1 are complete
  std::uint64_t base_ = 0;                       // steps 0..base_−1 were handed on
  std::uint64_t samples_lost_ = 0;               // of the steps handed on
  std::optional<LostStep> first_lost_;
  std::uint32_t prev_hold_ = 0, prev_lost_ = 0;  // the masks of the newest state handed on
  std::uint64_t newest_state_ = 0;               // the newest state's step taken
  std::optional<std::uint64_t> stopped_end_;     // finish(true): the record's end
  bool final_state_ = false;
  std::uint32_t reassignable_ = 0;  // bit j: joint j + 1 reported lost since its owner was set
  bool released_ = false;           // finish ran
};

}  // namespace armloop::supervisor
