#include "plant_service/lockstep_barrier.h"

#include <algorithm>
#include <string>

#include "common/errors.h"

namespace armloop::plant {

namespace {

void check_positive(std::chrono::milliseconds d, const char* what) {
  if (d.count() <= 0) {
    throw ConfigError(std::string("lockstep: ") + what + " must be > 0 ms, got " +
                      std::to_string(d.count()));
  }
}

}  // namespace

void LockstepBarrierParams::validate() const {
  // Bit j of a std::uint32_t is joint j; 31 leaves the top bit clear (the arm itself is capped at
  // kMaxJoints, common/joint_vector.h).
  if (joints < 1 || joints > 31) {
    throw ConfigError("lockstep: joints must be in 1..31, got " + std::to_string(joints));
  }
  check_positive(soft_timeout, "the soft timeout");
  check_positive(loss_timeout, "the loss timeout");
  check_positive(resend_interval, "the resend interval");
  check_positive(max_wait, "the longest wait");
}

LockstepBarrier::LockstepBarrier(const LockstepBarrierParams& params)
    : p_(params), n_(params.joints) {
  p_.validate();
}

void LockstepBarrier::begin_step(std::uint64_t k, std::uint32_t lost_mask, Clock::time_point now) {
  k_ = k;
  step_start_ = now;
  // Every joint that is live, or lost with its controller back (rejoining).
  expected_ = (all_joints() & ~lost_mask) | rejoining_;
  have_ = 0;
  republished_ = step_start_;
  warned_ = false;
}

void LockstepBarrier::answered(int joint0) {
  if (joint0 < 0 || joint0 >= n_) return;
  have_ |= 1u << joint0;
}

void LockstepBarrier::answered_joints(std::uint32_t joints) { have_ |= joints & all_joints(); }

void LockstepBarrier::rejoin(int joint0) {
  if (joint0 < 0 || joint0 >= n_) return;
  rejoining_ |= 1u << joint0;
}

BarrierActions LockstepBarrier::check_clock(Clock::time_point now) {
  BarrierActions a;
  const auto waited = now - step_start_;
  // The loss first, and alone: the step goes on at once (or the run ends), so a resend or a
  // warning for it would come too late to matter.
  if (waited > p_.loss_timeout) {
    const std::uint32_t missing = expected_ & ~have_;
    a.loss_timeout = true;
    a.missing = missing;
    if (p_.end_run_on_loss) {
      a.end_run = true;
      return a;
    }
    // A restarted controller that did not answer in time is not lost again (it already is): it
    // is no longer waited for until it reports READY once more.
    a.late_rejoiners = missing & rejoining_;
    a.lose = missing & ~rejoining_;
    rejoining_ &= ~missing;
    expected_ &= have_;  // the step goes on without them
    return a;
  }
  // A restarted controller may have matched after state k went out: send it again.
  if (rejoining_ != 0 && now - republished_ > p_.resend_interval) {
    a.resend = rejoining_ & ~have_;
    republished_ = now;
  }
  if (!warned_ && waited > p_.soft_timeout) {
    warned_ = true;
    a.soft_timeout = true;
  }
  return a;
}

LockstepBarrier::Clock::duration LockstepBarrier::next_check(Clock::time_point now) const {
  Clock::time_point next = now + p_.max_wait;
  next = std::min(next, step_start_ + p_.loss_timeout);
  if (!warned_) next = std::min(next, step_start_ + p_.soft_timeout);
  if (rejoining_ != 0) next = std::min(next, republished_ + p_.resend_interval);
  return std::max(next - now, Clock::duration(kMinWait));
}

}  // namespace armloop::plant
