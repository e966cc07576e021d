// A joint controller's checkpoints (docs/faults.md, "Restart and resume"): the snapshot of its
// whole state (JointController::save_state: weights, gains, delay lines, PID memory) that it
// publishes every faults.checkpoint_period_s and at the end of the run, and, for a controller
// started again mid-run, the choice of the checkpoint it resumes from. Pure and deterministic: no
// DDS entities, no threads, no I/O, no logging; a periodic snapshot does not allocate.
//
// Resuming, as the node drives it at start-up, once the plant's status says the run is under way:
//   offer(c) for every checkpoint the supervisor's store holds (every joint's), in arrival order;
//   has_offer() → restore(controller): true if the latest of this run and joint fits it, and the
//   controller then continues from offered().step() (StepResponder::resume_at); false: it starts
//   from the scenario's initial state.
#pragma once

#include <cstdint>
#include <string>

#include "controller_service/joint_controller.h"
#include "idl/armloop.h"

namespace armloop::controller {

// The most doubles a checkpoint carries: idl/armloop.idl's JointCheckpoint.state bound.
inline constexpr std::size_t kCheckpointStateBound = 1024;

class CheckpointKeeper {
 public:
  // Joint `joint`'s (1-based) checkpoints of run `run_id`, for `controller` (its name, cut to the
  // 32 characters of JointCheckpoint.controller, and its state size, allocated here once), one
  // every `period_steps` (RunBasics::checkpoint_period_steps, ≥ 1) answered steps. Throws
  // ConfigError if the controller's state is larger than a checkpoint carries.
  CheckpointKeeper(const JointController& controller, int joint, std::uint64_t run_id,
                   std::uint64_t period_steps);

  // After the answer that made `steps` steps answered: a periodic checkpoint is due.
  bool due(std::uint64_t steps) const { return steps % period_steps_ == 0; }
  // `controller`'s whole state after `steps` answered steps (the next step to answer), in the
  // sample built at construction: no allocation. Valid until the next snapshot.
  const msg::JointCheckpoint& snapshot(const JointController& controller, std::uint64_t steps);
  // The same at the end of the run, with a neuro-PID's learned weights in text (what
  // save_weights writes, `scenario` naming the run's scenario in it) for the supervisor to save.
  const msg::JointCheckpoint& final_snapshot(const JointController& controller, std::uint64_t steps,
                                             const std::string& scenario);

  // A checkpoint from the store: kept if it is of this run and joint, replacing an earlier one
  // (the latest is the one to resume from). Returns whether it was kept.
  bool offer(const msg::JointCheckpoint& stored);
  bool has_offer() const { return has_offer_; }
  // The checkpoint kept; meaningful when has_offer().
  const msg::JointCheckpoint& offered() const { return offered_; }
  // The offered checkpoint's state into `controller`, if it fits: taken by the same controller (by
  // name) and restore_state accepts it. False, and `controller` unchanged, otherwise (or with no
  // offer).
  bool restore(JointController& controller) const;

 private:
  std::uint64_t period_steps_;
  msg::JointCheckpoint snapshot_;  // joint, run, controller and state size set once
  msg::JointCheckpoint offered_;
  bool has_offer_ = false;
};

}  // namespace armloop::controller
