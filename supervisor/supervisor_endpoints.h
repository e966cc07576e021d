// The supervisor's DDS endpoints for one run (docs/interfaces.md: topics, partitions, QoS): the
// scenario and its events out; PlantState, every joint's commands (all partitions) and the
// plant's LoopStatistics in, into the recorder; the others' status in, into the peer table; the
// controllers' checkpoints in, kept and served again on the durable store topic. No run logic:
// supervisor_node.cc drives them.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "idl/armloopPubSubTypes.h"
#include "supervisor/joint_owners.h"
#include "supervisor/peer_table.h"
#include "supervisor/step_recorder.h"

namespace armloop::supervisor {

namespace fdds = eprosima::fastdds::dds;

class SupervisorEndpoints {
 public:
  SupervisorEndpoints(dds::Participant& p, std::uint64_t run_id, int joints);

  void write_scenario(msg::RunScenario& s);
  // Event `kind` for `step` (the next event id, this run).
  void write_event(msg::EventKind kind, std::uint64_t step, double value);
  // EVENT_JOINT_OWNER: joint a.joint + 1 owned by a.claim's writer from `step` on.
  void write_owner(const JointOwners::Assignment& a, std::uint64_t step);

  // Every sample received since the last call into the recorder: states (their lost mask to the
  // owners), then commands — the owners' only (with their writer's id: the recorder replays the
  // plant's gate); every other writer's counted and named by `owners` —, then the plant's
  // statistics, then checkpoints (kept, served again). True if a state or command arrived.
  bool drain(StepRecorder& recorder, JointOwners& owners);
  // RecorderProgress: the newest state taken so far and whether the record is `complete`, if
  // either changed since the last call (lockstep's flow control: the plant waits while it is too
  // far ahead of it; and at the end, until the record is complete).
  void write_progress(bool complete);

  // Every status sample and departure into the peer table (a second plant process is warned of),
  // and the controllers' claims and departures into `owners`.
  void poll_status(PeerTable& peers, JointOwners& owners);
  // Each joint's latest checkpoint text received (0-based joint), kept after its controller went.
  const std::map<int, std::string>& checkpoints() const { return checkpoints_; }
  void take_checkpoints();

 private:
  std::uint64_t run_id_;
  int n_;
  std::uint64_t event_id_ = 0;
  fdds::DataWriter* scenario_writer_ = nullptr;
  fdds::DataWriter* event_writer_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  std::unique_ptr<dds::StatusWatch> status_watch_;
  fdds::DataReader* state_reader_ = nullptr;
  fdds::DataReader* command_reader_ = nullptr;
  fdds::DataReader* checkpoint_reader_ = nullptr;
  fdds::DataWriter* store_writer_ = nullptr;
  fdds::DataReader* stats_reader_ = nullptr;
  fdds::DataWriter* progress_writer_ = nullptr;
  std::uint32_t newest_state_ = 0;   // the newest PlantState step of this run taken
  std::uint32_t progress_sent_ = 0;  // the step the last RecorderProgress said
  bool complete_sent_ = false;       // and whether it said complete
  std::map<int, std::string> checkpoints_;
  msg::PlantState state_;
  msg::JointCommand command_;
  msg::JointCheckpoint checkpoint_;
};

}  // namespace armloop::supervisor
