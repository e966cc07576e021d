#include "common/dds_participant.h"

#include <fastrtps/types/TypesBase.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "common/errors.h"
#include "common/input_file.h"
#include "idl/armloopTypeObject.h"

namespace armloop::dds {

namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// The shipped profiles: in the source tree when run from a build, under share/ when installed.
std::vector<fs::path> profile_dirs() {
  return {fs::path(ARMLOOP_SOURCE_DIR) / "config" / "dds",
          fs::path(ARMLOOP_INSTALL_DATADIR) / "armloop" / "dds"};
}

// Each XML file is loaded once per process (the factory keeps the profiles).
void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::vector<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& f : loaded) {
    if (f == file) return;
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError("--profile " + file + ": not a valid Fast DDS XML profile file");
  }
  loaded.push_back(file);
}

}  // namespace

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) {
  return {static_cast<int32_t>(d.count() / 1000000000),
          static_cast<uint32_t>(d.count() % 1000000000)};
}

WriterGuid writer_guid(const fdds::InstanceHandle_t& h) {
  WriterGuid g{};
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = h.value[i];
  return g;
}

WriterGuid writer_guid(const fdds::DataWriter* writer) {
  const eprosima::fastrtps::rtps::GUID_t& guid = writer->guid();
  WriterGuid g{};
  for (std::size_t i = 0; i < 12; ++i) g[i] = guid.guidPrefix.value[i];
  for (std::size_t i = 0; i < 4; ++i) g[12 + i] = guid.entityId.value[i];
  return g;
}

std::uint64_t writer_id(const fdds::InstanceHandle_t& h) {
  return armloop::writer_id(writer_guid(h));
}

std::int32_t publication_matches(fdds::DataWriter* writer) {
  fdds::PublicationMatchedStatus s;
  writer->get_publication_matched_status(s);
  return s.current_count;
}

std::int32_t subscription_matches(fdds::DataReader* reader) {
  fdds::SubscriptionMatchedStatus s;
  reader->get_subscription_matched_status(s);
  return s.current_count;
}

std::string profile_file(const std::string& profile) {
  if (profile.find('/') != std::string::npos || fs::path(profile).extension() == ".xml") {
    if (!fs::exists(profile)) throw ConfigError("--profile " + profile + ": no such file");
    // Fast DDS reads the file whole, and blocks on a FIFO: a regular file of bounded size only.
    try {
      check_input_file(profile, kMaxProfileBytes, "DDS profile");
    } catch (const InputError& e) {
      throw ConfigError("--profile " + std::string(e.what()));
    }
    return profile;
  }
  std::string known;
  for (const auto& dir : profile_dirs()) {
    if (fs::exists(dir / (profile + ".xml"))) return (dir / (profile + ".xml")).string();
    if (known.empty() && fs::is_directory(dir)) {
      for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() == ".xml") {
          known += (known.empty() ? "" : ", ") + entry.path().stem().string();
        }
      }
    }
  }
  throw ConfigError("--profile " + profile + ": unknown profile (shipped: " +
                    (known.empty() ? std::string("none found") : known) +
                    "; or give the path of an XML file)");
}

fdds::DomainParticipantQos load_profile(const std::string& profile) {
  const std::string file = profile_file(profile);
  load_profiles_once(file);
  fdds::DomainParticipantQos qos;
  if (fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
          "armloop", qos) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError("--profile " + file + ": has no participant profile named 'armloop'");
  }
  return qos;
}

Participant::Participant(int domain_id, const std::string& profile, const std::string& name)
    : domain_id_(domain_id) {
  if (domain_id < 0 || domain_id > 232) {
    throw ConfigError("--domain " + std::to_string(domain_id) + ": must be within 0..232");
  }
  fdds::DomainParticipantQos qos = load_profile(profile);
  registerarmloopTypes();  // TypeObjects: generic DDS tools can introspect the types (idempotent)
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  qos.name(name);
  participant_ = factory->create_participant(domain_id, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("DDS: cannot create the participant '" + name + "' on domain " +
                             std::to_string(domain_id));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("DDS: cannot create the publisher or subscriber of '" + name + "'");
  }
  // The profile's data-sharing choice (its data_writer / data_reader profiles named "armloop"),
  // over the topics' own QoS: a profile without shared memory has none of it either.
  fdds::DataWriterQos wq;
  if (publisher_->get_datawriter_qos_from_profile("armloop", wq) == ReturnCode_t::RETCODE_OK) {
    writer_data_sharing_ = wq.data_sharing();
  }
  fdds::DataReaderQos rq;
  if (subscriber_->get_datareader_qos_from_profile("armloop", rq) == ReturnCode_t::RETCODE_OK) {
    reader_data_sharing_ = rq.data_sharing();
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  for (auto& [pub, w] : writers_) pub->delete_datawriter(w);
  for (auto& [sub, r] : readers_) sub->delete_datareader(r);
  participant_->delete_publisher(publisher_);
  participant_->delete_subscriber(subscriber_);
  for (auto& [name, pub] : partition_publishers_) participant_->delete_publisher(pub);
  for (auto& [name, sub] : partition_subscribers_) participant_->delete_subscriber(sub);
  for (auto& [name, t] : topics_) participant_->delete_topic(t);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic_of(const std::string& name, fdds::TopicDataType* type) {
  const auto it = topics_.find(name);
  fdds::TypeSupport support(type);  // owns `type` from here on
  if (it != topics_.end()) return it->second;
  if (participant_->find_type(support.get_type_name()).empty()) {
    support.register_type(participant_);
  }
  fdds::Topic* t =
      participant_->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("DDS: cannot create the topic " + name);
  topics_[name] = t;
  return t;
}

namespace {

// " in partition P" for an entity in a partition, "" outside one.
std::string where(const std::string& partition) {
  return partition.empty() ? "" : " in partition " + partition;
}

}  // namespace

fdds::Publisher* Participant::publisher_in(const std::string& partition) {
  if (partition.empty()) return publisher_;
  auto& pub = partition_publishers_[partition];
  if (pub == nullptr) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    pub = participant_->create_publisher(qos);
    if (pub == nullptr) throw std::runtime_error("DDS: cannot create a publisher in " + partition);
  }
  return pub;
}

fdds::Subscriber* Participant::subscriber_in(const std::string& partition) {
  if (partition.empty()) return subscriber_;
  auto& sub = partition_subscribers_[partition];
  if (sub == nullptr) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    sub = participant_->create_subscriber(qos);
    if (sub == nullptr) throw std::runtime_error("DDS: cannot create a subscriber in " + partition);
  }
  return sub;
}

fdds::DataWriter* Participant::writer(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                                      fdds::DataWriterListener* listener,
                                      const std::string& partition) {
  fdds::Publisher* pub = publisher_in(partition);
  fdds::DataWriterQos q = qos;
  if (writer_data_sharing_) q.data_sharing() = *writer_data_sharing_;
  fdds::DataWriter* w = pub->create_datawriter(topic, q, listener);
  if (w == nullptr) {
    throw std::runtime_error("DDS: cannot create a writer on " + topic->get_name() +
                             where(partition) +
                             " (its QoS inconsistent, or access control "
                             "does not permit it: Fast DDS's log says which)");
  }
  writers_.emplace_back(pub, w);
  return w;
}

fdds::DataReader* Participant::reader(fdds::TopicDescription* topic, const fdds::DataReaderQos& qos,
                                      fdds::DataReaderListener* listener,
                                      const std::string& partition) {
  fdds::Subscriber* sub = subscriber_in(partition);
  fdds::DataReaderQos q = qos;
  if (reader_data_sharing_) q.data_sharing() = *reader_data_sharing_;
  fdds::DataReader* r = sub->create_datareader(topic, q, listener);
  if (r == nullptr) {
    throw std::runtime_error("DDS: cannot create a reader on " + topic->get_name() +
                             where(partition) +
                             " (its QoS inconsistent, or access control "
                             "does not permit it: Fast DDS's log says which)");
  }
  readers_.emplace_back(sub, r);
  return r;
}

}  // namespace armloop::dds
