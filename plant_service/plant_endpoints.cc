#include "plant_service/plant_endpoints.h"

#include "common/dds_topics.h"

namespace armloop::plant {

using dds::publication_matches;
using dds::subscription_matches;

PlantEndpoints::PlantEndpoints(dds::Participant& p, dds::MatchedReaders& matched, int joints,
                               std::chrono::microseconds period)
    : matched_(matched) {
  state_writer_ = p.writer(p.topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic),
                           dds::loop_writer_qos(), &matched);
  fdds::Topic* joint_topic = p.topic<msg::JointStatePubSubType>(dds::kJointStateTopic);
  joint_writers_.reserve(static_cast<std::size_t>(joints));
  for (int i = 0; i < joints; ++i) {
    joint_writers_.push_back(p.writer(joint_topic, dds::joint_state_writer_qos(), &matched,
                                      dds::joint_partition(i + 1)));
  }
  // Keep all: every command is taken and checked (a flood on a joint's instance cannot push the
  // owner's command out of a keep-last history before the gate sees it).
  fdds::DataReaderQos command_qos = dds::loop_reader_qos(true);
  if (period.count() > 0) dds::set_deadline(command_qos, 3 * period);
  fdds::Topic* command_topic = p.topic<msg::JointCommandPubSubType>(dds::kCommandTopic);
  command_readers_.reserve(static_cast<std::size_t>(joints));
  for (int i = 0; i < joints; ++i) {
    command_readers_.push_back(p.reader(command_topic, command_qos, dds::joint_partition(i + 1)));
  }
  event_reader_ =
      p.reader(p.topic<msg::ScenarioEventPubSubType>(dds::kEventTopic), dds::event_reader_qos());
  progress_reader_ = p.reader(p.topic<msg::RecorderProgressPubSubType>(dds::kRecorderProgressTopic),
                              dds::progress_reader_qos());
  stats_writer_ = p.writer(p.topic<msg::LoopStatisticsPubSubType>(dds::kLoopStatisticsTopic),
                           dds::statistics_writer_qos());
  status_reader_ = p.reader(p.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                            dds::status_reader_qos());
  status_watch_ = std::make_unique<dds::StatusWatch>(status_reader_);
}

int PlantEndpoints::command_writers_matched() const {
  int n = 0;
  for (fdds::DataReader* r : command_readers_) n += subscription_matches(r) >= 1 ? 1 : 0;
  return n;
}

int PlantEndpoints::joint_readers_matched() const {
  int n = 0;
  for (fdds::DataWriter* w : joint_writers_) n += publication_matches(w) >= 1 ? 1 : 0;
  return n;
}

int PlantEndpoints::state_readers_matched() const { return publication_matches(state_writer_); }

std::string PlantEndpoints::matches(int state_readers_expected) const {
  const std::string n = std::to_string(command_readers_.size());
  return "command writers " + std::to_string(command_writers_matched()) + "/" + n +
         ", joint-state readers " + std::to_string(joint_readers_matched()) + "/" + n +
         ", plant-state readers " + std::to_string(state_readers_matched()) + "/" +
         std::to_string(state_readers_expected);
}

void PlantEndpoints::write_joint_state(int joint0, msg::JointState& s) {
  joint_writers_[static_cast<std::size_t>(joint0)]->write(&s);
}

bool PlantEndpoints::write_state(msg::PlantState& s) {
  return static_cast<bool>(state_writer_->write(&s));
}

void PlantEndpoints::write_statistics(msg::LoopStatistics& s) { stats_writer_->write(&s); }

}  // namespace armloop::plant
