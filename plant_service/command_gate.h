// What stands between the DDS command topic and the plant: every JointCommand is checked before
// it may be applied, and every refusal is counted by reason (docs/architecture.md, the sync
// contract; summary.json `rejected`). Pure: no DDS, no I/O; the plant node feeds it the fields of
// each sample and the id of the writer that sent it.
//
// A command is applied only if it is of this run, for a joint 1..n, finite, within the torque
// limit (the scenario's, else kHardTorqueLimit), for the right step (lockstep: the step the plant
// waits for; freerun: not newer than the plant's step, not older than the joint's last applied
// one), and from the writer that owns the joint: the writer of the joint's first accepted
// command owns it until the joint is declared lost (release(); the equivalent of EXCLUSIVE
// ownership).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "common/joint_vector.h"

namespace armloop::plant {

enum class Rejection : int {
  kNone = -1,
  kWrongRun = 0,
  kJoint,
  kNonFinite,
  kOverLimit,
  kStale,
  kFuture,
  kForeignWriter,
};
inline constexpr int kRejectionKinds = 7;
const char* rejection_name(Rejection r);  // "wrong_run", "joint", ...

// Without a scenario limit, |τ| above this is refused as absurd [N·m].
inline constexpr double kHardTorqueLimit = 1e6;

class CommandGate {
 public:
  CommandGate(int joints, std::uint64_t run_id, std::optional<double> torque_limit, bool freerun);

  // Checks a command (joint 1-based, as on the wire) against plant step k. On acceptance the
  // writer becomes (or stays) the joint's owner and the step its last applied one.
  // `channel_joint`: the joint whose partition it came in (0: any); another joint's command
  // there is a foreign writer's.
  Rejection check(std::uint64_t run_id, int joint, std::uint64_t step, double torque,
                  std::uint64_t writer, std::uint64_t k, int channel_joint = 0);

  // Joint `joint` (1-based) lost its controller: the next valid writer may own it (the writer of
  // a restarted controller), as EXCLUSIVE ownership passes on when the owner's liveliness lapses.
  void release(int joint) { owned_[static_cast<std::size_t>(joint - 1)] = false; }

  std::uint64_t count(Rejection r) const { return counts_[static_cast<std::size_t>(r)]; }
  std::uint64_t total() const;

 private:
  int joints_;
  std::uint64_t run_id_;
  double limit_;
  bool freerun_;
  std::array<std::uint64_t, kMaxJoints> owner_{};
  std::array<bool, kMaxJoints> owned_{};
  std::array<std::uint64_t, kMaxJoints> last_step_{};
  std::array<bool, kMaxJoints> applied_{};
  std::array<std::uint64_t, kRejectionKinds> counts_{};
};

}  // namespace armloop::plant
