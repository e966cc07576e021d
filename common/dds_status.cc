#include "common/dds_status.h"

#include <unistd.h>

#include <random>

#include "common/cli.h"
#include "common/dds_topics.h"

namespace armloop::dds {

namespace {

std::string hostname() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

}  // namespace

StatusPublisher::StatusPublisher(Participant& participant, const std::string& name)
    : writer_(participant.writer(participant.topic<msg::ParticipantStatusPubSubType>(kStatusTopic),
                                 status_writer_qos())),
      name_(name),
      host_(hostname()),
      started_(cli::process_start()) {
  std::random_device rd;
  instance_ = ((static_cast<std::uint64_t>(rd()) << 32) ^ rd()) & ((1ULL << 52) - 1);
  publish(msg::PARTICIPANT_STARTING, 0);
}

void StatusPublisher::publish(msg::ParticipantState state, std::uint64_t run_id, std::uint32_t step,
                              const std::string& message) {
  if (state == msg::PARTICIPANT_READY && startup_s_ == 0.0) {
    startup_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }
  msg::ParticipantStatus s;
  s.participant(name_.substr(0, 32));
  s.run_id(run_id);
  s.state(state);
  s.host(host_.substr(0, 64));
  s.pid(static_cast<std::uint32_t>(getpid()));
  s.instance(instance_);
  s.startup_s(startup_s_);
  s.step(step);
  s.message(message.substr(0, 256));
  s.command_writer(command_writer_);
  writer_->write(&s);
}

void StatusPublisher::flush(std::chrono::milliseconds timeout) {
  writer_->wait_for_acknowledgments(to_duration(timeout));
}

bool StatusWatch::next(msg::ParticipantStatus& sample, Gone& gone) {
  gone.name.clear();
  // The samples first: whatever a process said before it went (a plant's DONE just before it
  // exits) is read before it is reported gone.
  fdds::SampleInfo info;
  while (reader_->take_next_sample(&sample, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    bool known = false;
    for (Writer& w : writers_) known = known || w.handle == info.publication_handle;
    if (!known) {
      writers_.push_back(
          {info.publication_handle, {sample.participant().to_string(), sample.instance()}});
    }
    return true;
  }
  fdds::LivelinessChangedStatus live;
  if (reader_->get_liveliness_changed_status(live) ==
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      live.alive_count_change + live.not_alive_count_change < 0) {
    // A writer left the count (unmatched: its participant is gone). A writer that merely lost
    // liveliness moves from alive to not alive, total unchanged: a 1 s link outage or a loaded
    // host does that, and it comes back (hosts_link_down_freerun, hosts_secure_intruder).
    for (const Writer& w : writers_) {
      if (w.handle == live.last_publication_handle) pending_.push_back(w.who);
    }
  }
  if (!pending_.empty()) {
    gone = pending_.back();
    pending_.pop_back();
    return true;
  }
  return false;
}

std::vector<WriterGuid> StatusWatch::writers_named(const std::string& name) const {
  std::vector<WriterGuid> out;
  for (const Writer& w : writers_) {
    if (w.who.name == name) out.push_back(writer_guid(w.handle));
  }
  return out;
}

std::string state_name(msg::ParticipantState state) {
  switch (state) {
    case msg::PARTICIPANT_STARTING:
      return "starting";
    case msg::PARTICIPANT_READY:
      return "ready";
    case msg::PARTICIPANT_RUNNING:
      return "running";
    case msg::PARTICIPANT_DONE:
      return "done";
    case msg::PARTICIPANT_FAILED:
      return "failed";
    case msg::PARTICIPANT_STOPPED:
      return "stopped";
  }
  return "?";
}

}  // namespace armloop::dds
