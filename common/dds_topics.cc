#include "common/dds_topics.h"

#include "common/joint_vector.h"

namespace armloop::dds {

namespace {

eprosima::fastrtps::Duration_t duration(std::chrono::microseconds d) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return {
      static_cast<int32_t>(s.count()),
      static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(d - s).count())};
}

template <class Qos>
void reliable(Qos& qos) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
}

// Reliable, volatile, the newest sample only: a value that only its latest state matters for
// (the recorder's progress). The writer's and the reader's the same.
template <class Qos>
Qos newest_only(Qos qos) {
  reliable(qos);
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  return qos;
}

// As newest_only, transient-local: what a late joiner must still get (the scenario, a
// checkpoint, a status). The writer's and the reader's the same.
template <class Qos>
Qos durable(Qos qos) {
  qos = newest_only(qos);
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return qos;
}

// Every event kept (keep all): the plant must hold each before it sees the run start.
template <class Qos>
Qos keep_all(Qos qos) {
  qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  return qos;
}

// The status writer's and reader's liveliness: a process is gone once its lease runs out.
template <class Qos>
void status_liveliness(Qos& qos) {
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = duration(kStatusLease);
}

}  // namespace

fdds::DataWriterQos durable_writer_qos() { return durable(fdds::DATAWRITER_QOS_DEFAULT); }
fdds::DataReaderQos durable_reader_qos() { return durable(fdds::DATAREADER_QOS_DEFAULT); }
fdds::DataWriterQos event_writer_qos() { return keep_all(durable_writer_qos()); }
fdds::DataReaderQos event_reader_qos() { return keep_all(durable_reader_qos()); }

fdds::DataWriterQos loop_writer_qos() {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  reliable(qos);
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // Keep last kLoopHistoryDepth per instance: write() never blocks, whatever a reader does.
  // It was keep all (blocking up to 2 s) so that a recorder that lagged slowed the writer instead
  // of losing samples; but then any reader that matched and did not acknowledge stalled the loop
  // (issue 18, measured with a Cyclone DDS reader that never took: joints lost, 1 614 instead of
  // 3 577 steps/s, a record unlike the in-process one). The recorder is kept within the history
  // by lockstep's own flow control instead (RecorderProgress: kRecorderWindowSteps), and what it
  // misses in a free run is counted (samples_lost). The history grows on demand, so data-sharing
  // is off: it preallocates max_samples x the sample's size up front (a 31 MB PlantState segment
  // in the plant); the shared-memory transport serves the same host.
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = kLoopHistoryDepth;
  qos.resource_limits().max_samples = 16 * kLoopHistoryDepth;
  qos.resource_limits().max_instances = 16;
  qos.resource_limits().max_samples_per_instance = kLoopHistoryDepth;
  qos.data_sharing().off();
  qos.reliability().max_blocking_time = duration(std::chrono::seconds(2));
  // Heartbeats every 100 ms (Fast DDS: 3 s): after a link outage a reader asks for what it
  // missed on the next heartbeat, so this bounds the recovery (docs/multi-host.md).
  qos.reliable_writer_qos().times.heartbeatPeriod = duration(std::chrono::milliseconds(100));
  // No heartbeat piggybacked on the data. Fast DDS 2.9 adds one to every sample once the history
  // is full or its oldest sample is not acknowledged by every reader (StatefulWriter::
  // send_heartbeat_piggyback_nts_), which is always so beside a reader that does not acknowledge:
  // each sample then made every healthy reader answer with an ACKNACK (issue 18; beside a stopped
  // reader, lockstep ran at 0.78 of a clean run's steps/s with them, 0.85 without: same machine,
  // three runs each). The periodic heartbeat above does the reliability.
  qos.reliable_writer_qos().disable_heartbeat_piggyback = true;
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

fdds::DataWriterQos statistics_writer_qos() {
  fdds::DataWriterQos qos = loop_writer_qos();
  // About one sample a second: 64 are a minute of a recorder that does not read.
  qos.history().depth = 64;
  qos.resource_limits().max_samples = 64;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = 64;
  return qos;
}

std::string joint_partition(int joint) { return "joint-" + std::to_string(joint); }

fdds::DataWriterQos joint_state_writer_qos() {
  fdds::DataWriterQos qos = loop_writer_qos();
  // Keep last, never blocking: a killed controller's reader stays matched until its participant's
  // lease runs out, and a keep-all writer then fills and blocks the plant (measured: a 2 s stall
  // and 1239 missed periods in a free run with one controller killed). Controllers take every
  // state as it comes (lockstep waits for them anyway); 500 per joint is 1 s at 500 Hz.
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 500;
  qos.resource_limits().max_samples_per_instance = 500;
  qos.resource_limits().max_samples = 500 * 16;
  return qos;
}

fdds::DataReaderQos loop_reader_qos(bool keep_all) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  reliable(qos);
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // No data-sharing, as on the loop writers: with a writer that allows it (Fast DDS's default: an
  // outside participant's), a reader reads from the writer's own keep-last pool, and a recorder
  // that drains in 10 ms batches found those samples overwritten (the supervisor saw none of an
  // outsider's 2 128 commands under ASan). Delivered into the reader's history instead.
  qos.data_sharing().off();
  if (keep_all) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    // Fast DDS's defaults (10 instances, 400 samples each) were too small: a recorder that
    // drains in 10 ms batches lost PlantState samples (400 are 0.14 s of a fast lockstep run),
    // and an arm of 11..16 joints has more instances. Room for every joint's instance and 2 s of
    // a fast run each; the history grows as needed.
    qos.resource_limits().max_instances = kMaxJoints;
    qos.resource_limits().max_samples_per_instance = 4000;
    qos.resource_limits().max_samples = kMaxJoints * 4000;
  } else {
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1;
  }
  return qos;
}

fdds::DataWriterQos progress_writer_qos() { return newest_only(fdds::DATAWRITER_QOS_DEFAULT); }
fdds::DataReaderQos progress_reader_qos() { return newest_only(fdds::DATAREADER_QOS_DEFAULT); }

fdds::DataWriterQos status_writer_qos() {
  fdds::DataWriterQos qos = durable_writer_qos();
  status_liveliness(qos);
  qos.liveliness().announcement_period = duration(kStatusLease / 4);
  return qos;
}

fdds::DataReaderQos status_reader_qos() {
  fdds::DataReaderQos qos = durable_reader_qos();
  status_liveliness(qos);
  return qos;
}

void set_deadline(fdds::DataWriterQos& qos, std::chrono::microseconds period) {
  qos.deadline().period = duration(period);
}
void set_deadline(fdds::DataReaderQos& qos, std::chrono::microseconds period) {
  qos.deadline().period = duration(period);
}

}  // namespace armloop::dds
