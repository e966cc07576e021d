// A joint's answer to the plant's state, as the distributed controller gives it: state k in,
// command k out. The reference at k and k + 1 (sample_reference), the controller's step on the
// input the in-process runner builds the same way (joint_input), the torque limited as the plant
// applies it (RunBasics::applied_torque), and the step's diagnostics in the command for the record
// (idl/armloop.idl, StepDiagnostics): the same code in the same order as
// supervisor/inprocess_runner.cc, which is what makes a lockstep record byte-identical to the
// in-process one. Pure and deterministic: no DDS entities, no threads, no I/O, no allocation per
// step (the command and the arm's signals are members, reused).
//
// It also keeps the step count: which states are answered already (a state sent again to a
// rejoining controller, or older than the checkpoint it resumed from).
#pragma once

#include <cstdint>

#include "controller_service/joint_controller.h"
#include "idl/armloop.h"
#include "run_contract/run_basics.h"

namespace armloop::controller {

class StepResponder {
 public:
  // Joint `joint` (1-based, as on the wire) of run `run_id`, stepping `controller` (which must
  // outlive it). `controller_run_id`: random per controller process start, in every command
  // (docs/interfaces.md: it tells which process wrote a command).
  StepResponder(const contract::RunBasics& run, int joint, std::uint64_t run_id,
                std::uint64_t controller_run_id, JointController& controller);

  // `state` is to be answered: this run's, this joint's, and not of a step answered already.
  bool wants(const msg::JointState& state) const {
    return state.run_id() == run_id_ && state.joint() == joint_ && state.step() >= steps_;
  }
  // A centralized controller's view of the whole arm at step k (the PlantState of that step,
  // before its JointState is answered): true, and the arm's measured q and q̇ taken, if `arm`
  // is this run's state of step k; false, and nothing changed, otherwise.
  bool take_arm(const msg::PlantState& arm, std::uint64_t k);
  // Answers `state` (for which wants() holds): its step k is answered, steps() is k + 1. The
  // command stays valid, unchanged, until the next answer.
  const msg::JointCommand& answer(const msg::JointState& state);

  // Resumed from a checkpoint taken after `steps` steps: the states before are answered already.
  // The next state answered is the plant's now: the controller is aligned on it first
  // (JointController::align, bumpless: its first torque is the one the plant applies, the
  // fallback's), so that it starts from the arm's state, not the checkpoint's.
  void resume_at(std::uint64_t steps) {
    steps_ = steps;
    align_next_ = true;
  }
  // The steps answered so far, i.e. the next step to answer.
  std::uint64_t steps() const { return steps_; }

 private:
  const contract::RunBasics& run_;
  std::uint64_t run_id_;
  std::uint16_t joint_;  // 1-based
  int i_;                // 0-based
  JointController& controller_;
  ArmSignals arm_;  // decentralized: only joint i's measured state is set
  JointVector q_d_next_;
  msg::JointCommand command_;
  std::uint64_t steps_ = 0;
  bool align_next_ = false;  // resumed: align the controller on the next state answered
};

}  // namespace armloop::controller
