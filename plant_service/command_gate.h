// What stands between the DDS command topic and the plant: every JointCommand is checked before
// it may be applied, and every refusal is counted by reason (docs/architecture.md, the sync
// contract; summary.json `rejected`). Pure: no DDS, no I/O; the plant node feeds it the fields of
// each sample and the id of the writer that sent it.
//
// A command is applied only if it is of this run, for a joint 1..n, finite, within the torque
// limit (its joint's in the scenario, else kHardTorqueLimit), for the right step (lockstep: the
// step the plant waits for; freerun: not newer than the plant's step, not older than the joint's
// last applied one), and from the writer that owns the joint: the one the supervisor named in the
// ownership handshake (assign(); docs/faults.md, "Ownership"). A joint nobody was assigned accepts
// nothing; a lost joint stays its owner's (its controller may come back) until the supervisor
// assigns it to a restarted controller's writer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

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
  // torque_limits: each joint's |τ| limit (none: kHardTorqueLimit), one per joint.
  CommandGate(int joints, std::uint64_t run_id,
              const std::vector<std::optional<double>>& torque_limits, bool freerun);
  // The same limit on every joint.
  CommandGate(int joints, std::uint64_t run_id, std::optional<double> torque_limit, bool freerun)
      : CommandGate(joints, run_id,
                    std::vector<std::optional<double>>(
                        static_cast<std::size_t>(std::clamp(joints, 0, kMaxJoints)), torque_limit),
                    freerun) {}

  // Checks a command (joint 1-based, as on the wire) against plant step k. On acceptance the
  // step becomes the joint's last applied one.
  // `channel_joint`: the joint whose partition it came in (0: any); another joint's command
  // there is a foreign writer's.
  Rejection check(std::uint64_t run_id, int joint, std::uint64_t step, double torque,
                  std::uint64_t writer, std::uint64_t k, int channel_joint = 0);

  // From now on joint `joint` (1-based; others ignored) is owned by `writer` (the id of the
  // writer GUID the handshake named: writer_id in common/writer_guid.h): every other writer's
  // command for it is refused as foreign_writer.
  void assign(int joint, std::uint64_t writer);
  // The joint has no owner again (nothing of it passes).
  void unassign(int joint);
  // The joint's owner, if assigned.
  std::optional<std::uint64_t> owner(int joint) const;

  std::uint64_t count(Rejection r) const { return counts_[static_cast<std::size_t>(r)]; }
  std::uint64_t total() const;

 private:
  int joints_;
  std::uint64_t run_id_;
  std::array<double, kMaxJoints> limit_{};
  bool freerun_;
  std::array<std::uint64_t, kMaxJoints> owner_{};
  std::array<bool, kMaxJoints> owned_{};
  std::array<std::uint64_t, kMaxJoints> last_step_{};
  std::array<bool, kMaxJoints> applied_{};
  std::array<std::uint64_t, kRejectionKinds> counts_{};
};

}  // namespace armloop::plant
