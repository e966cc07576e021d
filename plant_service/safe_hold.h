// What the plant applies to a joint whose controller has gone quiet (docs/faults.md): the fault
// policy of the scenario (`faults`), the detection of a lost joint, the fallback torque, and the
// bumpless hand-over back to a controller that returns. Pure: no DDS, no clock, no I/O; the plant
// node feeds it the accepted commands (from the CommandGate) and the step, and applies what it
// returns. Deterministic, allocation-free per step.
//
// Per joint, three states:
//   live      the controller's torque is applied;
//   lost      the fallback is applied: `brake` τ = −K_d q̇, `hold` the last applied torque for at
//             most hold_max_steps and then brake, or `zero`; always finite and within the limit;
//   handover  the controller is back: τ = τ_0 + α (τ_c − τ_0), α = r / (ramp_steps + 1) for the
//             r-th step since it returned, τ_0 the torque applied just before; then live.
// Detection: free-run: lost once the newest accepted command answers a step `loss_after_steps`
// or more periods old (3 at 500 Hz: 6 ms); lockstep: the plant declares the loss (lose()) when its
// wait for the step's command exceeds the lockstep timeout.
#pragma once

#include <array>
#include <cstdint>

#include "common/joint_vector.h"

namespace armloop::plant {

enum class Fallback { kBrake, kHold, kZero };
const char* fallback_name(Fallback f);  // "brake", "hold", "zero"

struct SafeHoldParams {
  Fallback fallback = Fallback::kBrake;  // faults.fallback, default brake (issue 5)
  JointVector brake_damping;             // K_d,i [N·m·s/rad] of the brake τ = −K_d q̇
  std::uint64_t hold_max_steps = 250;    // `hold`: the last torque at most this long, then brake
  std::uint64_t loss_after_steps = 3;    // free-run: lost when the newest command is this old
  std::uint64_t ramp_steps = 50;         // hand-over ramp length [steps] (0: switch at once)
  // Each joint's fallback and ramp torque is clamped to its limit [N·m]; empty: 1e6 on every joint.
  JointVector torque_limits;
  bool end_run_on_loss = false;  // faults.on_loss "end": the node ends the run instead
};

enum class JointMode : std::uint8_t { kLive, kLost, kHandover };

class SafeHold {
 public:
  // Throws ConfigError if a parameter is out of range (negative damping, zero loss_after_steps,
  // a non-positive limit) or `brake_damping` does not have n entries.
  SafeHold(const SafeHoldParams& params, int joints, bool freerun);

  // An accepted command of joint j (0-based) answering `step`, with its torque.
  void command(int j, std::uint64_t step, double torque);
  // Lockstep: the plant gave up waiting for joint j's command of step k.
  void lose(int j, std::uint64_t k);

  // The torque to apply over [t_k, t_k+1) for every joint, given the true joint rates (the brake
  // acts on the drive's real velocity). Runs free-run detection first. Returns the joints whose
  // mode changed since the previous apply (bit j; a lose() counts), for the node to log.
  std::uint32_t apply(std::uint64_t k, const JointVector& qdot, JointVector& tau);

  JointMode mode(int j) const { return mode_[static_cast<std::size_t>(j)]; }
  // Bit j: joint j is lost or handing over (the controller's torque is not wholly applied).
  std::uint32_t hold_mask() const;
  std::uint32_t lost_mask() const;
  // The step of joint j's newest accepted command (0 before any).
  std::uint64_t last_command_step(int j) const { return last_step_[static_cast<std::size_t>(j)]; }
  // The step at which joint j was last declared lost.
  std::uint64_t lost_at(int j) const { return lost_at_[static_cast<std::size_t>(j)]; }
  std::uint64_t losses(int j) const { return losses_[static_cast<std::size_t>(j)]; }
  const SafeHoldParams& params() const { return p_; }

 private:
  double fallback_torque(int j, std::uint64_t k, double qdot) const;
  void enter_lost(int j, std::uint64_t k);

  SafeHoldParams p_;
  int n_;
  bool freerun_;
  using PerJoint = std::array<std::uint64_t, kMaxJoints>;
  std::array<JointMode, kMaxJoints> mode_{};
  std::array<JointMode, kMaxJoints> reported_{};  // mode_ as of the last apply()
  PerJoint last_step_{}, lost_at_{}, handover_at_{}, losses_{};
  JointVector commanded_;         // the newest accepted command's torque
  JointVector applied_;           // the torque applied at the previous step
  JointVector held_;              // `hold`: the torque applied when the joint was lost
  JointVector ramp_from_;         // the torque applied just before the hand-over began
  std::uint32_t fresh_ = 0;       // lockstep: joints with a command for the current step
  std::uint32_t since_loss_ = 0;  // free-run: joints with a command newer than their loss
};

}  // namespace armloop::plant
