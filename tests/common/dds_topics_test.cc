// The QoS of docs/interfaces.md's topic table, and the --profile lookup.
#include "common/dds_topics.h"

#include <gtest/gtest.h>

#include "common/dds_participant.h"
#include "common/errors.h"

namespace armloop::dds {
namespace {

TEST(DdsTopicsTest, DurableTopicsKeepTheLatestForLateJoiners) {
  const auto w = durable_writer_qos();
  const auto r = durable_reader_qos();
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 1);
}

TEST(DdsTopicsTest, EventsKeepEverySample) {
  EXPECT_EQ(event_writer_qos().history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(event_reader_qos().history().kind, fdds::KEEP_ALL_HISTORY_QOS);
}

TEST(DdsTopicsTest, LoopReadersKeepAllOrTheNewest) {
  EXPECT_EQ(loop_writer_qos().reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(loop_reader_qos(true).history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(loop_reader_qos(false).history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(loop_reader_qos(false).history().depth, 1);
}

TEST(DdsTopicsTest, LoopWritersKeepTheLastSamplesAndNeverWaitForAReader) {
  // Keep last: no reader, slow, dead or not acknowledging, can block a loop writer (issue 18).
  // Same-host data-sharing would preallocate max_samples samples (docs/performance.md, footprint).
  for (const auto& q : {loop_writer_qos(), joint_state_writer_qos(), statistics_writer_qos(),
                        progress_writer_qos(), durable_writer_qos(), status_writer_qos()}) {
    EXPECT_EQ(q.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
    EXPECT_LE(q.history().depth, q.resource_limits().max_samples_per_instance);
  }
  EXPECT_EQ(loop_writer_qos().history().depth, kLoopHistoryDepth);
  EXPECT_EQ(loop_writer_qos().resource_limits().max_samples_per_instance, kLoopHistoryDepth);
  // The recorder's window is within what the writers keep, with room for a batch's lag.
  EXPECT_LE(2 * kRecorderWindowSteps, static_cast<std::uint32_t>(kLoopHistoryDepth));
  EXPECT_EQ(loop_writer_qos().data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(statistics_writer_qos().resource_limits().max_samples, 64);
  EXPECT_EQ(statistics_writer_qos().reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
}

TEST(DdsTopicsTest, StatusLivelinessLeaseAndDeadline) {
  EXPECT_EQ(status_writer_qos().liveliness().lease_duration.seconds, 1);
  EXPECT_EQ(status_reader_qos().liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  auto w = loop_writer_qos();
  set_deadline(w, std::chrono::microseconds(6000));
  EXPECT_EQ(w.deadline().period.seconds, 0);
  EXPECT_EQ(w.deadline().period.nanosec, 6000000u);
}

TEST(DdsProfilesTest, ShippedProfilesResolveAndUnknownOnesAreNamed) {
  for (const char* p : {"default", "udp", "discovery-server"}) {
    EXPECT_NE(profile_file(p).find(std::string(p) + ".xml"), std::string::npos) << p;
  }
  try {
    profile_file("nope");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nope"), std::string::npos) << what;
    EXPECT_NE(what.find("udp"), std::string::npos) << what;
  }
  EXPECT_THROW(profile_file("/no/such/profile.xml"), ConfigError);
}

TEST(DdsProfilesTest, ParticipantRejectsADomainOutOfRange) {
  EXPECT_THROW(Participant(233, "default", "test"), ConfigError);
}

}  // namespace
}  // namespace armloop::dds
