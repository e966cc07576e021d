// The supervisor's side of the ownership handshake (docs/faults.md, "Ownership"): each joint is
// owned by exactly one controller, the one whose READY the supervisor accepted, named by its
// command writer's GUID; the plant's gate, the recorder and the plant's JointStates follow that
// decision (ScenarioEvent EVENT_JOINT_OWNER), and every other writer is refused.
//
// Reads: controller-i's READY statuses of this run (claims: instance, command writer GUID, pid,
// host), the news that a process is gone, the plant's lost mask, and the writer of each command
// the supervisor receives. Decides: the owners at the start (each joint's latest claim), and, in
// the run, a claim by another process only once the owner is gone or its joint is lost (a
// restarted controller; never while the owner is alive and answering). Names: every writer that
// sent commands for a joint it does not own, and every claim it never accepted: each makes the
// run degraded (problems()). Pure: no DDS, no I/O, no logging.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/writer_guid.h"

namespace armloop::supervisor {

class JointOwners {
 public:
  // A controller's claim to its joint: its READY status.
  struct Claim {
    std::uint64_t instance = 0;  // ParticipantStatus.instance
    WriterGuid writer{};         // ParticipantStatus.command_writer
    std::uint32_t pid = 0;
    std::string host;
  };
  // A decision to publish: joint (0-based) owned by claim's writer from now on.
  struct Assignment {
    int joint = 0;
    Claim claim;
  };

  explicit JointOwners(int joints);

  // Controller-(joint + 1)'s READY status for this run. A claim without a writer GUID (null) is
  // ignored. The same instance claiming again changes nothing.
  void claim(int joint, const Claim& c);
  // That controller's process (its instance) is gone.
  void gone(int joint, std::uint64_t instance);
  // The plant's latest PlantState.lost_mask (bit j: joint j + 1 lost).
  void set_lost_mask(std::uint32_t mask) { lost_mask_ = mask; }

  // Every joint has a claim (the run can start).
  bool all_claimed() const;
  // The start: each joint owned by its latest claim. Call once, when all_claimed().
  std::vector<Assignment> start();
  // In the run: the claims accepted now (their joint's owner gone, or the joint lost), each once.
  std::vector<Assignment> accept_pending();

  // The id (writer_id of the GUID) of joint j's owner, if any: what the recorder's gate takes.
  std::optional<std::uint64_t> owner_id(int joint) const;
  const Claim* owner(int joint) const;
  // `instance` is joint j's owner or its pending claim (a READY said again changes nothing).
  bool knows(int joint, std::uint64_t instance) const;
  // A command for `joint` (0-based, in range) from `writer`: counted and kept if not the owner's.
  // Returns true if it is the owner's. Allocates only for a writer not seen before.
  bool note_command(int joint, const WriterGuid& writer);

  // What the verdict lists (each a reason for degraded): "joint 1: 10000 commands from writer
  // 01.0f.…|0.0.1.3, which does not own it (the owner is …)"; "joint 2: controller instance …
  // (pid …) claimed it while its owner was alive: not accepted" (a claim that came when it could
  // be accepted, but too late for the run, is not one: the fault report says the joint never
  // came back).
  std::vector<std::string> problems() const;
  // How many commands came from writers that did not own their joint.
  std::uint64_t foreign_commands() const;

 private:
  struct Joint {
    std::optional<Claim> owner;
    std::vector<Claim> former;     // owners before the current one (restarts)
    std::optional<Claim> pending;  // the newest claim not (yet) accepted
    bool owner_gone = false;
  };
  struct Foreign {
    int joint = 0;
    WriterGuid writer{};
    std::uint64_t count = 0;
    bool former_owner = false;
  };

  // A new claim for joint j may be accepted: its owner is gone, or the joint lost.
  bool acceptable(int joint) const;

  int n_;
  bool started_ = false;
  std::uint32_t lost_mask_ = 0;
  std::vector<Joint> joints_;
  std::vector<Foreign> foreign_;
};

}  // namespace armloop::supervisor
