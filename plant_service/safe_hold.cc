#include "plant_service/safe_hold.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/errors.h"

namespace armloop::plant {

const char* fallback_name(Fallback f) {
  switch (f) {
    case Fallback::kBrake:
      return "brake";
    case Fallback::kHold:
      return "hold";
    case Fallback::kZero:
      return "zero";
  }
  return "?";
}

SafeHold::SafeHold(const SafeHoldParams& params, int joints, bool freerun)
    : p_(params), n_(joints), freerun_(freerun) {
  if (joints < 1 || joints > kMaxJoints) throw ConfigError("safe hold: joints out of range");
  if (p_.brake_damping.size() != joints) {
    throw ConfigError("faults.brake_damping: " + std::to_string(p_.brake_damping.size()) +
                      " values for " + std::to_string(joints) + " joints");
  }
  if (!p_.brake_damping.allFinite() || (p_.brake_damping.array() < 0.0).any()) {
    throw ConfigError("faults.brake_damping: must be finite and >= 0");
  }
  if (p_.loss_after_steps < 1) throw ConfigError("faults.detect_periods: must be >= 1");
  if (p_.torque_limits.size() == 0) p_.torque_limits = JointVector::Constant(joints, 1e6);
  if (p_.torque_limits.size() != joints || !p_.torque_limits.allFinite() ||
      !(p_.torque_limits.array() > 0.0).all()) {
    throw ConfigError("safe hold: one torque limit per joint, each finite and > 0");
  }
  commanded_ = JointVector::Zero(joints);
  ramp_from_ = JointVector::Zero(joints);
  applied_ = JointVector::Zero(joints);
  held_ = JointVector::Zero(joints);
}

void SafeHold::command(int j, std::uint64_t step, double torque) {
  const auto u = static_cast<std::size_t>(j);
  if (step < last_step_[u]) return;  // the gate passes only newer ones; be safe anyway
  last_step_[u] = step;
  commanded_[j] = torque;
  fresh_ |= 1u << j;
  if (mode_[u] == JointMode::kLost) since_loss_ |= 1u << j;
}

void SafeHold::lose(int j, std::uint64_t k) {
  if (mode_[static_cast<std::size_t>(j)] != JointMode::kLost) enter_lost(j, k);
}

void SafeHold::enter_lost(int j, std::uint64_t k) {
  const auto u = static_cast<std::size_t>(j);
  mode_[u] = JointMode::kLost;
  lost_at_[u] = k;
  ++losses_[u];
  held_[j] = applied_[j];
  since_loss_ &= ~(1u << j);
}

double SafeHold::fallback_torque(int j, std::uint64_t k, double qdot) const {
  const auto brake = [&] { return -p_.brake_damping[j] * qdot; };
  switch (p_.fallback) {
    case Fallback::kZero:
      return 0.0;
    case Fallback::kHold:
      if (k - lost_at_[static_cast<std::size_t>(j)] < p_.hold_max_steps) return held_[j];
      return brake();
    case Fallback::kBrake:
      break;
  }
  return brake();
}

std::uint32_t SafeHold::apply(std::uint64_t k, const JointVector& qdot, JointVector& tau) {
  std::uint32_t changed = 0;
  tau.resize(n_);
  for (int j = 0; j < n_; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const std::uint32_t bit = 1u << j;
    const JointMode before = reported_[u];  // as of the last apply (lose() may have changed it)
    // A command is current if it answers this step (lockstep) or is younger than the loss
    // bound (free-run).
    const bool current = freerun_ ? k < last_step_[u] + p_.loss_after_steps : (fresh_ & bit) != 0;
    switch (mode_[u]) {
      case JointMode::kLive:
      case JointMode::kHandover:
        if (freerun_ && !current) enter_lost(j, k);
        break;
      case JointMode::kLost:
        if (current && (!freerun_ || (since_loss_ & bit))) {
          mode_[u] = JointMode::kHandover;
          handover_at_[u] = k;
          ramp_from_[j] = applied_[j];  // the ramp starts where the fallback left the torque
        }
        break;
    }
    if (mode_[u] == JointMode::kHandover && k - handover_at_[u] >= p_.ramp_steps) {
      mode_[u] = JointMode::kLive;
    }
    double t = 0.0;
    const double q_dot = std::isfinite(qdot[j]) ? qdot[j] : 0.0;
    switch (mode_[u]) {
      case JointMode::kLive:
        t = commanded_[j];
        break;
      case JointMode::kLost:
        t = fallback_torque(j, k, q_dot);
        break;
      case JointMode::kHandover: {
        // r-th step since the controller returned (r = 1 .. ramp_steps here), from the torque
        // applied just before: the switch adds at most |τ_c − τ_0| / (ramp_steps + 1) per step,
        // whatever the fallback would have done next (a hold running out, a brake's q̇).
        const double alpha =
            static_cast<double>(k - handover_at_[u] + 1) / static_cast<double>(p_.ramp_steps + 1);
        t = ramp_from_[j] + alpha * (commanded_[j] - ramp_from_[j]);
        break;
      }
    }
    if (!std::isfinite(t)) t = 0.0;
    tau[j] = std::clamp(t, -p_.torque_limits[j], p_.torque_limits[j]);
    if (mode_[u] != before) changed |= bit;
    reported_[u] = mode_[u];
  }
  applied_ = tau;
  fresh_ = 0;
  return changed;
}

std::uint32_t SafeHold::hold_mask() const {
  std::uint32_t m = 0;
  for (int j = 0; j < n_; ++j) {
    if (mode_[static_cast<std::size_t>(j)] != JointMode::kLive) m |= 1u << j;
  }
  return m;
}

std::uint32_t SafeHold::lost_mask() const {
  std::uint32_t m = 0;
  for (int j = 0; j < n_; ++j) {
    if (mode_[static_cast<std::size_t>(j)] == JointMode::kLost) m |= 1u << j;
  }
  return m;
}

}  // namespace armloop::plant
