// The plant's DDS endpoints for one run (docs/interfaces.md: topics, partitions, QoS): PlantState
// and each joint's JointState out, each joint's JointCommands in (one reader per joint's
// partition: access control grants controller i that partition only), the supervisor's events
// in, LoopStatistics out, the others' status in. No run logic: plant_node.cc drives them.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/matched_readers.h"
#include "idl/armloopPubSubTypes.h"

namespace armloop::plant {

namespace fdds = eprosima::fastdds::dds;

class PlantEndpoints {
 public:
  // `period`: free-run's step (the command readers' deadline is 3 periods); 0 in lockstep.
  // `matched`: the process's record of its writers' matches (outlives the participant's writers).
  PlantEndpoints(dds::Participant& p, dds::MatchedReaders& matched, int joints,
                 std::chrono::microseconds period);

  // Matched right now: joints whose partition has a command writer (its controller) and a
  // joint-state reader, and readers of PlantState (the recorder, centralized controllers).
  int command_writers_matched() const;
  int joint_readers_matched() const;
  int state_readers_matched() const;
  // "command writers a/n, joint-state readers b/n, plant-state readers c/m" for a readiness error.
  std::string matches(int state_readers_expected) const;
  // Named, not counted (matched_readers.h): joint i's state writer (0-based) is matched with a
  // reader of `peer`'s participant (its owner), the PlantState writer with one of `peer`'s (the
  // supervisor's).
  bool joint_writer_matched_with(int joint0, const WriterGuid& peer) const {
    return matched_.matched_with(joint_writers_[static_cast<std::size_t>(joint0)], peer);
  }
  bool state_writer_matched_with(const WriterGuid& peer) const {
    return matched_.matched_with(state_writer_, peer);
  }

  // Writers take the sample by reference: DDS serializes it, never keeps or changes it.
  void write_joint_state(int joint0, msg::JointState& s);
  // False when DDS refused the sample (keep last: never for a slow reader; resource limits).
  bool write_state(msg::PlantState& s);
  void write_statistics(msg::LoopStatistics& s);

  const std::vector<fdds::DataReader*>& command_readers() const { return command_readers_; }
  fdds::DataReader* event_reader() const { return event_reader_; }
  fdds::DataReader* progress_reader() const { return progress_reader_; }
  dds::StatusWatch& status_watch() { return *status_watch_; }

 private:
  const dds::MatchedReaders& matched_;
  fdds::DataWriter* state_writer_ = nullptr;
  std::vector<fdds::DataWriter*> joint_writers_;  // [i]: joint i + 1's partition
  fdds::DataWriter* stats_writer_ = nullptr;
  std::vector<fdds::DataReader*> command_readers_;  // [i]: joint i + 1's partition
  fdds::DataReader* event_reader_ = nullptr;
  fdds::DataReader* progress_reader_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  std::unique_ptr<dds::StatusWatch> status_watch_;
};

}  // namespace armloop::plant
