// The plant's side of the lockstep sync contract (docs/architecture.md, "The sync contract"):
// which joints step k still awaits, the soft timeout (warned once per step), the loss timeout (a
// joint that late is lost, or the run ends with faults.on_loss: end), and the resends of state k
// to a lost joint's restarted controller, which may have matched after state k went out. Pure and
// deterministic: no DDS, no threads, no I/O, no clock (time is passed in), no allocation per step.
//
// It decides; the plant node acts. What it does not own: DDS (taking and checking commands,
// publishing states; the CommandGate), the safe hold (SafeHold: which joints are lost, their
// fallback torque; the barrier only reports whom to lose), the arm, logging and statistics.
//
// One step, as the node drives it (the listener's lock held throughout):
//   begin_step(k, hold.lost_mask(), t0)   waits for the live joints and the rejoining ones;
//   answered(j) / answered_joints(mask)   per accepted command for step k;
//   complete() → finish_step()            the node advances the arm, then begins step k + 1;
//   check_clock(now)                      the main thread's look at the clock: loss, resend, warn;
//   next_check(now)                       how long the main thread may sleep before that look.
// rejoin(j) marks a lost joint whose controller reported READY again: from the next begin_step the
// step waits for it too, until it answers one (finish_step) or misses the loss timeout.
#pragma once

#include <chrono>
#include <cstdint>

namespace armloop::plant {

struct LockstepBarrierParams {
  int joints = 2;                               // n, 1..31 (bit j of every mask is joint j + 1)
  std::chrono::milliseconds soft_timeout{100};  // --soft-timeout-ms: warn once per step, count
  // faults.lockstep_timeout_s, else --hard-timeout-ms: a joint this late is lost (or the run ends)
  std::chrono::milliseconds loss_timeout{5000};
  bool end_run_on_loss = false;                   // faults.on_loss: end
  std::chrono::milliseconds resend_interval{20};  // a rejoining controller's state k, sent again
  std::chrono::milliseconds max_wait{50};         // the main thread looks at least this often
                                                  // (the stop signal)

  // Throws ConfigError naming the value if joints is out of 1..31 or a duration is not > 0. A soft
  // timeout at or above the loss timeout is allowed (the plant's flags and the scenario's
  // lockstep_timeout_s are set independently): the loss then comes first and the soft warning is
  // never said.
  void validate() const;
};

// What the clock says the node must do now (check_clock), in the order the node acts on it. Past
// the loss timeout (loss_timeout set) nothing else is asked: with end_run the node ends the run;
// otherwise, joint by joint from the lowest, it warns about each late rejoiner and loses each
// joint in `lose`, then steps on (the step is complete). Else a resend, then the soft warning.
struct BarrierActions {
  bool loss_timeout = false;         // the step waited longer than the loss timeout
  std::uint32_t lose = 0;            // joints to declare lost (SafeHold::lose)
  std::uint32_t late_rejoiners = 0;  // rejoining joints that did not answer in time: warn only
  std::uint32_t resend = 0;          // joints whose state k must be sent again (may be 0)
  bool soft_timeout = false;         // the soft warning, the first time this step
  bool end_run = false;              // end_run_on_loss and the loss timeout passed
  std::uint32_t missing = 0;         // with loss_timeout: the joints that did not answer
};

class LockstepBarrier {
 public:
  using Clock = std::chrono::steady_clock;

  // The shortest wait next_check returns: a deadline already past is looked at again at once,
  // without spinning on the lock.
  static constexpr std::chrono::microseconds kMinWait{100};

  // Throws ConfigError if the parameters are out of range (validate()).
  explicit LockstepBarrier(const LockstepBarrierParams& params);

  // Step k starts at `now` (before the node's work for the step: events, the peers' status, state
  // k out): it waits for every joint not in lost_mask (SafeHold::lost_mask() once the peers'
  // status has been read), plus the rejoining ones. Resets the answers and the soft warning.
  void begin_step(std::uint64_t k, std::uint32_t lost_mask, Clock::time_point now);
  // An accepted command of joint j (0-based) for the step under way. A repeat is harmless; a joint
  // out of 0..n−1 is ignored.
  void answered(int joint0);
  // The same for every joint in `joints` (bit j: joint j; bits of no joint are ignored).
  void answered_joints(std::uint32_t joints);
  // A lost joint's controller reported READY again (the node checks that the joint is lost): the
  // steps from the next begin_step on wait for it. Out of 0..n−1: ignored.
  void rejoin(int joint0);

  // Every awaited joint answered.
  bool complete() const { return (have_ & expected_) == expected_; }
  // The step is complete and done: the rejoining joints that answered are back in the loop. Call
  // before the next begin_step.
  void finish_step() { rejoining_ &= ~have_; }

  // The clock of the step under way at `now`. Past the loss timeout: with end_run_on_loss, end_run
  // and the missing joints, nothing else changes; otherwise the missing rejoining joints are only
  // reported (late_rejoiners) and no longer rejoining, the other missing ones are to be lost, and
  // the step stops waiting for all of them (complete() is then true: the node steps on). Else,
  // with a joint rejoining, every resend_interval its state is due again for the rejoining joints
  // that have not answered; and past the soft timeout the warning, once per step.
  BarrierActions check_clock(Clock::time_point now);
  // How long after `now` check_clock may next have something to do: the soft deadline (unless
  // said), the loss deadline, the next resend (a joint rejoining); at most max_wait, at least
  // kMinWait.
  Clock::duration next_check(Clock::time_point now) const;

  std::uint64_t step() const { return k_; }
  std::uint32_t expected() const { return expected_; }  // the joints step k waits for
  std::uint32_t have() const { return have_; }          // the joints that answered step k
  std::uint32_t rejoining() const { return rejoining_; }
  std::uint32_t all_joints() const { return n_ >= 32 ? ~0u : (1u << n_) - 1u; }
  const LockstepBarrierParams& params() const { return p_; }

 private:
  LockstepBarrierParams p_;
  int n_;
  std::uint64_t k_ = 0;
  Clock::time_point step_start_{}, republished_{};  // step k's start, its latest resend
  std::uint32_t expected_ = 0, have_ = 0;           // joints waited for, joints that answered
  std::uint32_t rejoining_ = 0;                     // lost joints whose controller is back
  bool warned_ = false;                             // the soft timeout said for this step
};

}  // namespace armloop::plant
