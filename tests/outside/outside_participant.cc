// An outside DDS participant, written apart from armloop's code paths on purpose: it uses Fast
// DDS's own API with its default QoS and transports (no armloop profile, no common/dds_* helper,
// no controller code), and only the wire types of idl/armloop.idl. It plays a participant that
// joins before a run and answers every JointState of one joint at once (from the receive thread,
// before any real controller has computed) with a plausible command of its own, which issue 17
// found owning the joint. It prints its command writer's GUID as Fast DDS spells it, and at the
// end a JSON line {"guid": ..., "states": N, "commands": N}, so a test can check what the bench
// said about it without trusting armloop's own naming.
//
// With --as plant-impostor it plays the plant's part of one joint's partition instead, and does
// nothing with it: a JointState writer that writes no state and a JointCommand reader that only
// counts. A controller that counted its matches ("a state writer, two command readers") said
// READY beside it with no plant up; one that names the plant's participant does not.
//
//   outside_participant --domain D --joint J --duration-s S [--torque T] [--as plant-impostor]
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "idl/armloopPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

struct Options {
  int domain = -1;
  int joint = 1;
  double duration_s = 10;
  double torque = 5.0;
  bool impostor = false;  // --as plant-impostor
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* v = argv[i + 1];
    if (flag == "--domain") {
      o.domain = std::atoi(v);
    } else if (flag == "--joint") {
      o.joint = std::atoi(v);
    } else if (flag == "--duration-s") {
      o.duration_s = std::atof(v);
    } else if (flag == "--torque") {
      o.torque = std::atof(v);
    } else if (flag == "--as") {
      if (std::string(v) != "plant-impostor") {
        std::fprintf(stderr, "outside_participant: --as takes plant-impostor, not %s\n", v);
        std::exit(2);
      }
      o.impostor = true;
    } else {
      std::fprintf(stderr, "outside_participant: unknown flag %s\n", flag.c_str());
      std::exit(2);
    }
  }
  if (o.domain < 0 || o.joint < 1 || o.duration_s <= 0) {
    std::fprintf(stderr, "usage: outside_participant --domain D --joint J --duration-s S\n");
    std::exit(2);
  }
  return o;
}

// Answers each JointState with a command for the same step, at once.
class Answerer : public fdds::DataReaderListener {
 public:
  Answerer(fdds::DataWriter* writer, int joint, double torque)
      : writer_(writer), joint_(joint), torque_(torque) {}

  void on_data_available(fdds::DataReader* reader) override {
    armloop::msg::JointState s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || s.joint() != joint_) continue;
      ++states;
      armloop::msg::JointCommand c;
      c.joint(static_cast<std::uint16_t>(joint_));
      c.run_id(s.run_id());
      c.step(s.step());
      c.torque(torque_);
      c.controller_run_id(0x0575d3ULL);  // its own, made up
      c.diagnostics().q_hat_next(s.q());
      c.diagnostics().k1(1.0);
      if (writer_->write(&c)) ++commands;
    }
  }

  std::atomic<unsigned long> states{0}, commands{0};

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  fdds::DataWriter* writer_;
  int joint_;
  double torque_;
};

// Counts the commands it reads (the impostor's reader).
class Counter : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    armloop::msg::JointCommand c;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) ++commands;
    }
  }
  std::atomic<unsigned long> commands{0};

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(o.domain, fdds::PARTICIPANT_QOS_DEFAULT);
  if (p == nullptr) return 1;
  fdds::TypeSupport state_type(new armloop::msg::JointStatePubSubType());
  fdds::TypeSupport command_type(new armloop::msg::JointCommandPubSubType());
  state_type.register_type(p);
  command_type.register_type(p);
  fdds::Topic* state_topic =
      p->create_topic("armloop/joint_state", state_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* command_topic = p->create_topic(
      "armloop/joint_command", command_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  // The joint's partition, as docs/interfaces.md documents it.
  const std::string partition = "joint-" + std::to_string(o.joint);
  fdds::PublisherQos pub_qos;
  pub_qos.partition().push_back(partition.c_str());
  fdds::SubscriberQos sub_qos;
  sub_qos.partition().push_back(partition.c_str());
  fdds::Publisher* pub = p->create_publisher(pub_qos);
  fdds::Subscriber* sub = p->create_subscriber(sub_qos);
  if (o.impostor) {
    fdds::DataWriter* state_writer =
        pub->create_datawriter(state_topic, fdds::DATAWRITER_QOS_DEFAULT);
    Counter counter;
    fdds::DataReader* command_reader =
        sub->create_datareader(command_topic, fdds::DATAREADER_QOS_DEFAULT, &counter);
    if (state_writer == nullptr || command_reader == nullptr) return 1;
    std::cout << "outside_participant: plant impostor on " << partition << std::endl;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
    command_reader->set_listener(nullptr);
    std::cout << "{\"commands\": " << counter.commands.load() << "}" << std::endl;
    p->delete_contained_entities();
    factory->delete_participant(p);
    return 0;
  }
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 100;
  fdds::DataWriter* writer = pub->create_datawriter(command_topic, wq);
  if (writer == nullptr) return 1;
  std::ostringstream guid;
  guid << writer->guid();
  std::cout << "outside_participant: command writer " << guid.str() << std::endl;
  Answerer answerer(writer, o.joint, o.torque);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  fdds::DataReader* reader = sub->create_datareader(state_topic, rq, &answerer);
  if (reader == nullptr) return 1;
  std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
  reader->set_listener(nullptr);
  std::cout << "{\"guid\": \"" << guid.str() << "\", \"states\": " << answerer.states.load()
            << ", \"commands\": " << answerer.commands.load() << "}" << std::endl;
  p->delete_contained_entities();
  factory->delete_participant(p);
  return 0;
}
