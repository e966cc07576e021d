// A Fast DDS domain participant with armloop's conventions: transports from a shipped XML profile
// (config/dds/<profile>.xml: default, udp, discovery-server), a domain id from --domain, topics
// created once per name, and everything deleted in the right order on destruction (which is what
// removes the shared-memory segments of a clean exit).
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/writer_guid.h"

namespace armloop::dds {

namespace fdds = eprosima::fastdds::dds;

// The XML file of a profile name ("default", "udp", "discovery-server") or a path to an XML file.
// Throws ConfigError naming the profiles there are.
std::string profile_file(const std::string& profile);
// The largest XML profile file read (the shipped ones are under 5 KiB).
inline constexpr std::size_t kMaxProfileBytes = std::size_t{1} << 20;
// Loads the profile's XML (once per process) and returns its "armloop" participant QoS: what a
// Participant is made with, and what the launcher checks before it starts any process. Throws
// ConfigError "--profile FILE: reason" (not a regular file, too large, bad XML, no 'armloop'
// participant profile).
fdds::DomainParticipantQos load_profile(const std::string& profile);

// Fast DDS's duration type from a std::chrono one.
eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d);
// The GUID of the writer of a sample (SampleInfo::publication_handle: Fast DDS puts the writer's
// GUID there), or of a writer of this process.
WriterGuid writer_guid(const fdds::InstanceHandle_t& publication_handle);
WriterGuid writer_guid(const fdds::DataWriter* writer);
// A 64-bit id of the writer of a sample, for ownership checks: writer_id(writer_guid(handle)).
std::uint64_t writer_id(const fdds::InstanceHandle_t& publication_handle);
// How many remote endpoints are matched right now.
std::int32_t publication_matches(fdds::DataWriter* writer);
std::int32_t subscription_matches(fdds::DataReader* reader);

class Participant {
 public:
  // Throws ConfigError (unknown profile, bad XML) or std::runtime_error (DDS refused).
  Participant(int domain_id, const std::string& profile, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic `name` of type T (registered on first use).
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    return topic_of(name, new PubSubType());
  }
  // A writer or reader in the participant's default publisher or subscriber, or, given a
  // partition, in a publisher or subscriber of that DDS partition (made once per name; "joint-*"
  // matches every partition of that form). Access control can grant a topic per partition: how a
  // controller's identity is limited to its own joint's commands. Throws std::runtime_error,
  // naming the topic and partition, if DDS refuses.
  fdds::DataWriter* writer(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                           fdds::DataWriterListener* listener = nullptr,
                           const std::string& partition = "");
  fdds::DataReader* reader(fdds::TopicDescription* topic, const fdds::DataReaderQos& qos,
                           fdds::DataReaderListener* listener = nullptr,
                           const std::string& partition = "");
  fdds::DataWriter* writer(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                           const std::string& partition) {
    return writer(topic, qos, nullptr, partition);
  }
  fdds::DataReader* reader(fdds::TopicDescription* topic, const fdds::DataReaderQos& qos,
                           const std::string& partition) {
    return reader(topic, qos, nullptr, partition);
  }

  fdds::DomainParticipant* get() const { return participant_; }
  int domain_id() const { return domain_id_; }

 private:
  fdds::Topic* topic_of(const std::string& name, fdds::TopicDataType* type);
  // The default publisher or subscriber for "", else the partition's.
  fdds::Publisher* publisher_in(const std::string& partition);
  fdds::Subscriber* subscriber_in(const std::string& partition);

  int domain_id_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, fdds::Publisher*> partition_publishers_;
  std::map<std::string, fdds::Subscriber*> partition_subscribers_;
  // From the profile's "armloop" data_writer / data_reader profiles, if it has them.
  std::optional<fdds::DataSharingQosPolicy> writer_data_sharing_, reader_data_sharing_;
  std::vector<std::pair<fdds::Publisher*, fdds::DataWriter*>> writers_;
  std::vector<std::pair<fdds::Subscriber*, fdds::DataReader*>> readers_;
};

}  // namespace armloop::dds
