#include "supervisor/supervisor_endpoints.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/dds_topics.h"
#include "common/joint_vector.h"

namespace armloop::supervisor {

using eprosima::fastrtps::types::ReturnCode_t;

SupervisorEndpoints::SupervisorEndpoints(dds::Participant& p, std::uint64_t run_id, int joints)
    : run_id_(run_id), n_(joints) {
  scenario_writer_ =
      p.writer(p.topic<msg::RunScenarioPubSubType>(dds::kScenarioTopic), dds::durable_writer_qos());
  event_writer_ =
      p.writer(p.topic<msg::ScenarioEventPubSubType>(dds::kEventTopic), dds::event_writer_qos());
  status_reader_ = p.reader(p.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                            dds::status_reader_qos());
  status_watch_ = std::make_unique<dds::StatusWatch>(status_reader_);
  state_reader_ = p.reader(p.topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic),
                           dds::loop_reader_qos(true));
  command_reader_ = p.reader(p.topic<msg::JointCommandPubSubType>(dds::kCommandTopic),
                             dds::loop_reader_qos(true), dds::kEveryJointPartition);
  checkpoint_reader_ = p.reader(p.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointTopic),
                                dds::durable_reader_qos());
  store_writer_ = p.writer(p.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointStoreTopic),
                           dds::durable_writer_qos());
  progress_writer_ = p.writer(p.topic<msg::RecorderProgressPubSubType>(dds::kRecorderProgressTopic),
                              dds::progress_writer_qos());
  stats_reader_ = p.reader(p.topic<msg::LoopStatisticsPubSubType>(dds::kLoopStatisticsTopic),
                           dds::loop_reader_qos(true));
}

void SupervisorEndpoints::write_scenario(msg::RunScenario& s) { scenario_writer_->write(&s); }

void SupervisorEndpoints::write_event(msg::EventKind kind, std::uint64_t step, double value) {
  msg::ScenarioEvent e;
  e.run_id(run_id_);
  e.event_id(++event_id_);
  e.kind(kind);
  e.effective_step(static_cast<std::uint32_t>(step));
  e.value(value);
  e.joint(0);
  event_writer_->write(&e);
}

void SupervisorEndpoints::write_progress(bool complete) {
  if (newest_state_ == progress_sent_ && complete == complete_sent_) return;
  msg::RecorderProgress p;
  p.run_id(run_id_);
  p.step(newest_state_);
  p.complete(complete);
  progress_writer_->write(&p);
  progress_sent_ = newest_state_;
  complete_sent_ = complete;
}

void SupervisorEndpoints::write_owner(const JointOwners::Assignment& a, std::uint64_t step) {
  msg::ScenarioEvent e;
  e.run_id(run_id_);
  e.event_id(++event_id_);
  e.kind(msg::EVENT_JOINT_OWNER);
  e.effective_step(static_cast<std::uint32_t>(step));
  e.value(static_cast<double>(a.claim.instance));
  e.joint(static_cast<std::uint16_t>(a.joint + 1));
  e.writer(a.claim.writer);
  event_writer_->write(&e);
}

bool SupervisorEndpoints::drain(StepRecorder& recorder, JointOwners& owners) {
  bool any = false;
  while (dds::take_valid(state_reader_, state_)) {
    any = true;
    if (state_.run_id() == run_id_) {
      owners.set_lost_mask(state_.lost_mask());
      newest_state_ = std::max(newest_state_, state_.step());
    }
    recorder.take_state(state_);
  }
  fdds::SampleInfo info;
  while (command_reader_->take_next_sample(&command_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    any = true;
    // Another writer's command for one of this run's joints: named (the verdict lists it), and
    // not recorded (the plant's gate refuses it as well). The rest goes through the recorder's
    // replay of the plant's gate, which counts nothing: the plant's counts are the run's.
    const int j = command_.joint() - 1;
    if (command_.run_id() == run_id_ && j >= 0 && j < n_ &&
        !owners.note_command(j, dds::writer_guid(info.publication_handle))) {
      continue;
    }
    recorder.take_command(command_, dds::writer_id(info.publication_handle));
  }
  msg::LoopStatistics st;
  while (dds::take_valid(stats_reader_, st)) recorder.take_statistics(st);
  take_checkpoints();
  return any;
}

// Keeps each joint's latest checkpoint and serves it on the durable store topic, so that it
// outlives the controller that wrote it (a restarted controller resumes from it).
void SupervisorEndpoints::take_checkpoints() {
  while (dds::take_valid(checkpoint_reader_, checkpoint_)) {
    if (checkpoint_.run_id() != run_id_ || checkpoint_.joint() < 1 || checkpoint_.joint() > n_) {
      continue;
    }
    if (!checkpoint_.checkpoint_text().empty()) {
      checkpoints_[checkpoint_.joint() - 1] = checkpoint_.checkpoint_text();
    }
    store_writer_->write(&checkpoint_);
  }
}

void SupervisorEndpoints::poll_status(PeerTable& peers, JointOwners& owners) {
  msg::ParticipantStatus s;
  dds::StatusWatch::Gone gone;
  // "controller-i" -> i - 1, or -1.
  const auto joint_of = [](const std::string& name) {
    if (name.rfind("controller-", 0) != 0) return -1;
    int j = 0;
    for (std::size_t i = 11; i < name.size(); ++i) {
      if (name[i] < '0' || name[i] > '9' || j > kMaxJoints) return -1;
      j = 10 * j + (name[i] - '0');
    }
    return j - 1;
  };
  while (status_watch_->next(s, gone)) {
    if (!gone.empty()) {
      peers.gone(gone.name, gone.instance);
      owners.gone(joint_of(gone.name), gone.instance);
      continue;
    }
    if (s.run_id() == run_id_ && s.state() == msg::PARTICIPANT_READY) {
      const int j = joint_of(s.participant().to_string());
      const JointOwners::Claim* owner = owners.owner(j);
      if (owner != nullptr && !owners.knows(j, s.instance())) {
        spdlog::warn(
            "supervisor: controller-{} instance {} (pid {}) claims joint {}: handed over "
            "once instance {} is gone or the joint lost",
            j + 1, s.instance(), s.pid(), j + 1, owner->instance);
      }
      owners.claim(j, {s.instance(), s.command_writer(), s.pid(), s.host().to_string()});
    }
    if (!peers.take(s)) {  // a second plant: the run's is known by then
      const msg::ParticipantStatus* plant = peers.last(0);
      spdlog::warn("supervisor: a second plant process (pid {}) showed up; the run keeps pid {}",
                   s.pid(), plant != nullptr ? plant->pid() : 0u);
    }
  }
}

}  // namespace armloop::supervisor
