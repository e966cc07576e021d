#include "plant_service/command_gate.h"

#include <cmath>
#include <string>

#include "common/errors.h"

namespace armloop::plant {

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::kWrongRun:
      return "wrong_run";
    case Rejection::kJoint:
      return "joint";
    case Rejection::kNonFinite:
      return "non_finite";
    case Rejection::kOverLimit:
      return "over_limit";
    case Rejection::kStale:
      return "stale";
    case Rejection::kFuture:
      return "future";
    case Rejection::kForeignWriter:
      return "foreign_writer";
    case Rejection::kNone:
      break;
  }
  return "none";
}

CommandGate::CommandGate(int joints, std::uint64_t run_id,
                         const std::vector<std::optional<double>>& torque_limits, bool freerun)
    : joints_(joints), run_id_(run_id), freerun_(freerun) {
  if (joints < 1 || joints > kMaxJoints ||
      torque_limits.size() != static_cast<std::size_t>(joints)) {
    throw ConfigError("command gate: " + std::to_string(torque_limits.size()) +
                      " torque limits for " + std::to_string(joints) + " joints");
  }
  for (std::size_t j = 0; j < torque_limits.size(); ++j) {
    limit_[j] = torque_limits[j].value_or(kHardTorqueLimit);
  }
}

Rejection CommandGate::check(std::uint64_t run_id, int joint, std::uint64_t step, double torque,
                             std::uint64_t writer, std::uint64_t k, int channel_joint) {
  Rejection r = Rejection::kNone;
  const auto j = static_cast<std::size_t>(joint - 1);
  if (run_id != run_id_) {
    r = Rejection::kWrongRun;
  } else if (joint < 1 || joint > joints_) {
    r = Rejection::kJoint;
  } else if (!std::isfinite(torque)) {
    r = Rejection::kNonFinite;
  } else if (std::abs(torque) > limit_[j]) {
    r = Rejection::kOverLimit;
  } else if (step > k) {
    r = Rejection::kFuture;
  } else if (freerun_ ? applied_[j] && step < last_step_[j] : step < k) {
    r = Rejection::kStale;
  } else if (!owned_[j] || owner_[j] != writer || (channel_joint != 0 && joint != channel_joint)) {
    r = Rejection::kForeignWriter;
  }
  if (r != Rejection::kNone) {
    ++counts_[static_cast<std::size_t>(r)];
    return r;
  }
  applied_[j] = true;
  last_step_[j] = step;
  return r;
}

void CommandGate::assign(int joint, std::uint64_t writer) {
  if (joint < 1 || joint > joints_) return;
  const auto j = static_cast<std::size_t>(joint - 1);
  owned_[j] = true;
  owner_[j] = writer;
}

void CommandGate::unassign(int joint) {
  if (joint >= 1 && joint <= joints_) owned_[static_cast<std::size_t>(joint - 1)] = false;
}

std::optional<std::uint64_t> CommandGate::owner(int joint) const {
  if (joint < 1 || joint > joints_) return std::nullopt;
  const auto j = static_cast<std::size_t>(joint - 1);
  if (!owned_[j]) return std::nullopt;
  return owner_[j];
}

std::uint64_t CommandGate::total() const {
  std::uint64_t t = 0;
  for (auto c : counts_) t += c;
  return t;
}

}  // namespace armloop::plant
