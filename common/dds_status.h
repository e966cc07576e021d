// Each process's ParticipantStatus on armloop/status: what the supervisor and the launcher use for
// the ready handshake, for the end of a run and to name a process that failed or vanished.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/dds_participant.h"
#include "idl/armloopPubSubTypes.h"

namespace armloop::dds {

class StatusPublisher {
 public:
  // `name`: "plant", "controller-2", "supervisor". Publishes STARTING at once.
  StatusPublisher(Participant& participant, const std::string& name);
  void publish(msg::ParticipantState state, std::uint64_t run_id, std::uint32_t step = 0,
               const std::string& message = "");
  const std::string& name() const { return name_; }
  // A controller's claim in the ownership handshake: its JointCommand writer's GUID, carried by
  // every status from now on (READY is the claim the supervisor accepts; docs/faults.md).
  void set_command_writer(const WriterGuid& writer) { command_writer_ = writer; }
  // Random per process start, < 2^52 (exact as a double): tells a restarted process apart.
  std::uint64_t instance() const { return instance_; }
  // Waits (bounded) until every matched reader acknowledged the statuses: call before exiting, so
  // that the last status (DONE, FAILED) is not lost with the process.
  void flush(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

 private:
  fdds::DataWriter* writer_;
  std::string name_;
  std::string host_;
  std::chrono::steady_clock::time_point started_;
  double startup_s_ = 0.0;
  std::uint64_t instance_ = 0;
  WriterGuid command_writer_{};
};

// How long a process's last status waits for acknowledgements as it exits with `exit_code`: 2 s,
// but 200 ms after a stop on request (130): Ctrl-C reaches every process, the supervisor's reader
// goes first, and the others then waited their whole 2 s for it (a stop took 2.2 s).
inline std::chrono::milliseconds exit_flush_timeout(int exit_code) {
  return std::chrono::milliseconds(exit_code == 130 ? 200 : 2000);
}

// Takes the next sample with valid data; false when none is left. Samples without data (an
// instance disposed or without writers) are skipped here; readers that care use take_any.
template <class T>
bool take_valid(fdds::DataReader* reader, T& sample) {
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) return true;
  }
  return false;
}

// Waits until `done()` holds, polling every millisecond (start-up and shutdown only, never on the
// per-step path). False on timeout or when `stop()` turns true first.
template <class Done, class Stop>
bool wait_until(Done done, Stop stop, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (stop() || std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

std::string state_name(msg::ParticipantState state);

// Reads armloop/status and tells which participants' processes are gone. Fast DDS 2.9 neither
// hands a reader an invalid sample when a writer's process dies nor (measured, with SIGKILL)
// reports the status writer's 1 s liveliness lease as lost: a killed plant went unnoticed for
// 10 s. What it does report is the writer leaving the reader's liveliness count when the dead
// participant's discovery lease (3 s in the shipped profiles) expires; this watches that count.
// (A lapse of the 1 s lease alone, which a link outage or a loaded host causes, is not a loss.)
class StatusWatch {
 public:
  // A process that is gone: its participant name and its ParticipantStatus.instance (two
  // processes may have carried the same name, e.g. a plant started again).
  struct Gone {
    std::string name;
    std::uint64_t instance = 0;
    bool empty() const { return name.empty(); }
  };

  explicit StatusWatch(fdds::DataReader* reader) : reader_(reader) {}
  // Takes the next status sample; false when none is left. Once the samples are read, sets
  // `gone` to a participant whose process is gone (then returns true with no sample), else
  // clears it: what a process said before it went comes before the news that it went.
  bool next(msg::ParticipantStatus& sample, Gone& gone);
  // The status writers of the participants named `name` ("plant") whose samples next() has taken:
  // how a process finds a peer's participant (its GUID prefix) for a ready condition
  // (matched_readers.h). Start-up only (it allocates).
  std::vector<WriterGuid> writers_named(const std::string& name) const;

 private:
  struct Writer {
    fdds::InstanceHandle_t handle;
    Gone who;
  };
  fdds::DataReader* reader_;
  std::vector<Writer> writers_;
  std::vector<Gone> pending_;  // gone, not yet reported
};

}  // namespace armloop::dds
