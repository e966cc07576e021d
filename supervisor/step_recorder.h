// The supervisor's recorder: the samples of a distributed run in, its RunRecord out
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
// Every step's storage is allocated once, in the constructor; take_state, take_command,
// take_statistics and advance never allocate. take_record moves the rows out and releases the
// rest: samples taken afterwards are ignored.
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
#include "supervisor/run_record.h"

namespace armloop::supervisor {

struct RecorderSpec {
  std::uint64_t steps = 0;             // N: states 0..N, commands 0..N−1
  int joints = 0;                      // n, 1..kMaxJoints
  double dt = 0.002;                   // [s]
  std::uint64_t loss_after_steps = 3;  // SafeHoldParams::loss_after_steps (the detection window)
  std::optional<double> torque_limit;  // the scenario's [N·m]
  std::uint64_t run_id = 0;            // samples of other runs are ignored
  plant::DivergenceBounds divergence;  // the plant's (PlantConfig::divergence)
};

class StepRecorder {
 public:
  // Throws ConfigError if joints is not 1..kMaxJoints.
  explicit StepRecorder(const RecorderSpec& spec);

  // A PlantState: ignored if of another run or past step N. The newest sample of a step wins.
  void take_state(const msg::PlantState& s);
  // A JointCommand through the plant's gate (`writer_id`: the id of the writer that sent it):
  // ignored if for step N or later or refused; its diagnostics go into the row.
  void take_command(const msg::JointCommand& c, std::uint64_t writer_id);
  // Keeps this run's "plant-run" LoopStatistics (the plant's whole-run statistics); the newest
  // wins.
  void take_statistics(const msg::LoopStatistics& s);

  // Advances over the steps that are complete: returns recorded().
  std::uint64_t advance();
  std::uint64_t recorded() const { return recorded_; }   // steps 0..recorded()−1 are complete
  bool has_final_state() const { return final_state_; }  // state N arrived
  // The first state out of the divergence bounds, if any arrived.
  const std::optional<plant::Divergence>& divergence() const { return divergence_; }
  // The steps the record holds: N, or up to the diverged state's.
  std::uint64_t end_step() const { return divergence_ ? divergence_->step : spec_.steps; }
  // Every step of the record is complete: up to the diverged state, or every step and state N.
  bool finished() const {
    return divergence_ ? recorded_ >= divergence_->step : recorded_ >= spec_.steps && final_state_;
  }
  // State k and every joint's command k arrived, or the plant held the joints without one (false
  // for k >= N and after take_record).
  bool step_complete(std::uint64_t k) const;
  // "step k: state, command of joint 2" for the first incomplete step, else "the final state" or
  // "none" ("" after take_record).
  std::string first_missing() const;
  const std::optional<msg::LoopStatistics>& run_statistics() const { return run_stats_; }

  // The record (once; throws std::logic_error after that): `labels` its controllers (one per
  // joint), `events` the scenario's (first; the fault events follow, ordered by step), q_d from
  // `reference` at t = k dt (throws ConfigError if it has fewer than n joints). It ends before a
  // diverged state (RunRecord::divergence names it). Steps without a state are left out; where no
  // state k + 1 reports the applied torque, u is the command limited as the plant would. The rows
  // move out and the samples are released afterwards.
  RunRecord take_record(const contract::Reference& reference, std::vector<std::string> labels,
                        std::vector<EventRow> events);

 private:
  // What arrived for step k, beside its rows.
  struct StepSamples {
    bool has_state = false;
    double payload_mass = 0;                          // PlantState.payload_mass [kg]
    std::uint32_t safe_hold_mask = 0, lost_mask = 0;  // PlantState's, as of state k
    std::uint32_t command_mask = 0;                   // bit j: joint j+1's command arrived
  };

  // Index of joint j (0-based) at step k in the step-major per-joint arrays.
  std::size_t slot(std::uint64_t k, int j) const {
    return static_cast<std::size_t>(k) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j);
  }
  std::uint32_t held_at(std::uint64_t k) const;
  void add_fault_events(RunRecord& rec) const;

  RecorderSpec spec_;
  int n_;
  plant::CommandGate gate_;
  std::vector<StepSamples> steps_;                 // 0..N
  std::vector<JointRow> rows_;                     // N x n, step-major: the record's rows
  std::vector<std::uint32_t> last_command_steps_;  // (N + 1) x n: PlantState.last_command_step
  std::vector<double> command_torques_;            // N x n: the commanded torque [N·m]
  // Per joint: the step of the newest diagnostics taken, and its guard-event count.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> guard_events_;
  std::optional<msg::LoopStatistics> run_stats_;
  std::optional<plant::Divergence> divergence_;  // the earliest state out of bounds
  std::uint64_t recorded_ = 0;                   // steps 0..recorded_−1 are complete
  bool final_state_ = false;
  std::uint32_t reassignable_ = 0;  // bit j: joint j + 1 reported lost since its owner was set
  bool released_ = false;           // take_record ran: the samples are gone
};

}  // namespace armloop::supervisor
