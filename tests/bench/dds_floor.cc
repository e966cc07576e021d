// armloop-bench-dds-floor: the middleware floor under armloop's lockstep loop (issue 8). Plain
// Fast DDS DCPS and nothing of armloop: one "plant" and n "controller" processes exchange samples
// of the same fields and keys as armloop's JointState and JointCommand (floor.idl), with the same
// QoS (reliable, volatile; states keep-last 500 per joint, commands keep-all; one partition
// "joint-i" per joint), in lockstep: the plant writes state k of every joint, each controller
// answers with command k, and when all n are in the plant writes state k + 1. No physics, no
// control law, no recording: the cost of the exchange alone, which armloop can approach but not
// beat.
//
// The fastest pattern found for this QoS: everything happens inside the DataReader listeners (the
// controller answers in its state reader's on_data_available; the plant writes the next step in
// its command readers'), so no thread wakes another per step. The keyed types keep Fast DDS 2.9
// from data-sharing, as they keep armloop.
//
//   armloop-bench-dds-floor --role plant --joints 2 --steps 20000 [--transport udp]
//   armloop-bench-dds-floor --role controller --joint 1 [--transport udp]
// The plant prints {"steps": ..., "seconds": ..., "steps_per_s": ..., "resends": ...} (steps 1..
// timed; a stalled step is sent again after 100 ms, see PlantLoop::wait); the controllers exit when
// the plant's states stop (its last sample has step = UINT32_MAX).
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "floorPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kLastStep = 0xffffffffu;  // the plant's "done"

std::string partition(int joint) { return "joint-" + std::to_string(joint); }

fdds::DomainParticipant* make_participant(int domain, const std::string& transport,
                                          const std::string& name) {
  fdds::DomainParticipantQos qos;
  qos.name(name);
  qos.wire_protocol().builtin.discovery_config.leaseDuration = {3, 0};
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {1, 0};
  if (transport == "udp") {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  auto* p = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
  if (p == nullptr) throw std::runtime_error("cannot create the participant");
  return p;
}

// A participant with both types registered and both topics made.
struct FloorParticipant {
  fdds::DomainParticipant* p;
  fdds::Topic* state_topic;
  fdds::Topic* command_topic;
};

FloorParticipant make_floor_participant(int domain, const std::string& transport,
                                        const std::string& name) {
  auto* p = make_participant(domain, transport, name);
  fdds::TypeSupport st(new ddsfloor::StatePubSubType()), ct(new ddsfloor::CommandPubSubType());
  st.register_type(p);
  ct.register_type(p);
  auto* state_topic =
      p->create_topic("floor/joint_state", st.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* command_topic =
      p->create_topic("floor/joint_command", ct.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (state_topic == nullptr || command_topic == nullptr) {
    throw std::runtime_error("cannot create the topics");
  }
  return {p, state_topic, command_topic};
}

// The QoS armloop's loop topics use (common/dds_topics.cc), restated.
fdds::DataWriterQos writer_qos(bool keep_last_500, bool udp) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = {2, 0};
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  if (keep_last_500) {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 500;
    q.resource_limits().max_samples_per_instance = 500;
    q.resource_limits().max_samples = 500 * 16;
  } else {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_samples = 32000;
    q.resource_limits().max_samples_per_instance = 2000;
  }
  q.resource_limits().max_instances = 16;
  q.reliable_writer_qos().times.heartbeatPeriod = {0, 100000000};
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (udp) q.data_sharing().off();
  return q;
}

fdds::DataReaderQos reader_qos(bool udp) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  if (udp) q.data_sharing().off();
  return q;
}

template <class Qos>
Qos in_partition(const std::string& p) {
  Qos q;
  q.partition().push_back(p.c_str());
  return q;
}

// Waits (bounded) until `writer` has `n` matched readers.
bool wait_matched(fdds::DataWriter* writer, int n, std::chrono::seconds limit) {
  const auto end = Clock::now() + limit;
  fdds::PublicationMatchedStatus st;
  while (Clock::now() < end) {
    writer->get_publication_matched_status(st);
    if (st.current_count >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// --- controller -------------------------------------------------------------------------------

class ControllerListener : public fdds::DataReaderListener {
 public:
  ControllerListener(fdds::DataWriter* writer, int joint) : writer_(writer) {
    command_.joint(static_cast<std::uint16_t>(joint));
    command_.controller_run_id(0x5eedULL);
  }
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&state_, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (state_.step() == kLastStep) {
        done_ = true;
        continue;
      }
      command_.run_id(state_.run_id());
      command_.step(state_.step());
      command_.torque(-2.0 * state_.q() - 0.5 * state_.qdot());  // something to compute
      writer_->write(&command_);
    }
  }
  std::atomic<bool> done_{false};

 private:
  fdds::DataWriter* writer_;
  ddsfloor::State state_;
  ddsfloor::Command command_;
};

// The other pattern, for comparison (--pattern waitset): the main thread waits on the reader's
// data-available condition, takes and answers; Fast DDS's receive thread wakes it per sample.
bool controller_waitset_loop(fdds::DataReader* reader, fdds::DataWriter* writer, int joint,
                             int timeout_s) {
  fdds::WaitSet waitset;
  fdds::StatusCondition& c = reader->get_statuscondition();
  c.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset.attach_condition(c);
  fdds::ConditionSeq active;
  ddsfloor::State state;
  ddsfloor::Command command;
  command.joint(static_cast<std::uint16_t>(joint));
  command.controller_run_id(0x5eedULL);
  fdds::SampleInfo info;
  const auto end = Clock::now() + std::chrono::seconds(timeout_s);
  while (Clock::now() < end) {
    waitset.wait(active, eprosima::fastrtps::Duration_t(0, 10000000));
    while (reader->take_next_sample(&state, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (state.step() == kLastStep) return true;
      command.run_id(state.run_id());
      command.step(state.step());
      command.torque(-2.0 * state.q() - 0.5 * state.qdot());
      writer->write(&command);
    }
  }
  return false;
}

int run_controller(int domain, const std::string& transport, int joint, int timeout_s,
                   bool waitset) {
  const bool udp = transport == "udp";
  const auto [p, state_topic, command_topic] =
      make_floor_participant(domain, transport, "floor-controller-" + std::to_string(joint));
  auto* pub = p->create_publisher(in_partition<fdds::PublisherQos>(partition(joint)));
  auto* sub = p->create_subscriber(in_partition<fdds::SubscriberQos>(partition(joint)));
  auto* writer = pub->create_datawriter(command_topic, writer_qos(false, udp));
  if (writer == nullptr) throw std::runtime_error("cannot create the command writer");
  // The state reader comes only once the plant's command reader has matched this writer: an
  // answer written before that would reach no one (volatile), and the plant would wait for it.
  if (!wait_matched(writer, 1, std::chrono::seconds(timeout_s))) {
    std::fprintf(stderr, "armloop-bench-dds-floor: the plant never matched joint %d\n", joint);
    return 1;
  }
  ControllerListener listener(writer, joint);
  auto* reader =
      sub->create_datareader(state_topic, reader_qos(udp), waitset ? nullptr : &listener);
  if (reader == nullptr) throw std::runtime_error("cannot create the state reader");
  bool done = false;
  if (waitset) {
    done = controller_waitset_loop(reader, writer, joint, timeout_s);
  } else {
    const auto end = Clock::now() + std::chrono::seconds(timeout_s);
    while (!listener.done_ && Clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    done = listener.done_;
    reader->set_listener(nullptr);
  }
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return done ? 0 : 1;
}

// --- recorder (--role recorder): armloop's supervisor traffic, for comparison -----------------

// Reads every joint's states and commands (all partitions), draining every 10 ms as armloop's
// supervisor does, and exits on the plant's last states. It adds to the exchange what recording
// every step costs the loop: a fourth process whose receive thread wakes for the samples.
int run_recorder(int domain, const std::string& transport, int joints, int timeout_s) {
  const bool udp = transport == "udp";
  const auto [p, state_topic, command_topic] =
      make_floor_participant(domain, transport, "floor-recorder");
  auto* sub = p->create_subscriber(in_partition<fdds::SubscriberQos>("joint-*"));
  fdds::DataReaderQos q = reader_qos(udp);
  q.resource_limits().max_instances = 16;
  q.resource_limits().max_samples_per_instance = 4000;
  q.resource_limits().max_samples = 16 * 4000;
  auto* states = sub->create_datareader(state_topic, q);
  auto* commands = sub->create_datareader(command_topic, q);
  if (states == nullptr || commands == nullptr) {
    throw std::runtime_error("cannot create the recorder's readers");
  }
  ddsfloor::State state;
  ddsfloor::Command command;
  fdds::SampleInfo info;
  int finished = 0;
  std::uint64_t taken = 0;
  const auto end = Clock::now() + std::chrono::seconds(timeout_s);
  while (finished < joints && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    while (states->take_next_sample(&state, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++taken;
      if (state.step() == kLastStep) ++finished;
    }
    while (commands->take_next_sample(&command, &info) == ReturnCode::RETCODE_OK) ++taken;
  }
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  std::fprintf(stderr, "armloop-bench-dds-floor: recorder took %llu samples\n",
               static_cast<unsigned long long>(taken));
  return finished == joints ? 0 : 1;
}

// --- plant ------------------------------------------------------------------------------------

class PlantLoop : public fdds::DataReaderListener {
 public:
  PlantLoop(std::vector<fdds::DataWriter*> writers, std::uint32_t steps)
      : writers_(std::move(writers)), steps_(steps), n_(static_cast<int>(writers_.size())) {}

  void start() {
    std::lock_guard<std::mutex> lock(mutex_);
    publish(0, all_);
  }
  void on_data_available(fdds::DataReader* reader) override { take(reader); }
  // The waitset pattern (--pattern waitset): this thread waits for commands and steps.
  bool run_waitset(const std::vector<fdds::DataReader*>& readers, std::chrono::seconds limit) {
    const auto end = Clock::now() + limit;
    fdds::WaitSet waitset;
    for (fdds::DataReader* r : readers) {
      fdds::StatusCondition& c = r->get_statuscondition();
      c.set_enabled_statuses(fdds::StatusMask::data_available());
      waitset.attach_condition(c);
    }
    fdds::ConditionSeq active;
    auto last_progress = Clock::now();
    std::uint32_t last_k = k_;
    while (!finished_) {
      if (Clock::now() >= end) return false;
      waitset.wait(active, eprosima::fastrtps::Duration_t(0, 10000000));
      for (fdds::DataReader* r : readers) take(r);
      if (k_ != last_k) {
        last_k = k_;
        last_progress = Clock::now();
      } else if (Clock::now() - last_progress > std::chrono::milliseconds(100)) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++resends_;  // as in wait()
        publish(k_, ~answered_ & all_);
        last_progress = Clock::now();
      }
    }
    return true;
  }
  void take(fdds::DataReader* reader) {
    fdds::SampleInfo info;
    ddsfloor::Command command;  // on the stack: each reader's listener may run in its own thread
    while (reader->take_next_sample(&command, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data || command.step() != k_) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (command.step() != k_ || command.joint() < 1 || command.joint() > n_) continue;
      // One bit per joint: a state sent again (see wait) may be answered twice.
      answered_ |= 1u << (command.joint() - 1u);
      if (answered_ != all_) continue;
      answered_ = 0;
      // The clock starts when step 0 is answered: it leaves out discovery's first hiccup (a
      // resent step 0), so a stall there cannot make the floor look slower than it is.
      if (k_ == 0) begin_ = Clock::now();
      if (++k_ == steps_) {
        end_ = Clock::now();
        finished_ = true;
        cv_.notify_all();
        continue;
      }
      publish(k_, all_);
    }
  }
  // Waits until the last step is answered. Discovery is asymmetric: a controller's reader may not
  // know the plant's writer yet when the plant's writer already knows the reader, and a volatile
  // reader may then drop the first state. So a step that stalls for 100 ms is sent again to the
  // joints that have not answered it (armloop's plant does the same for a rejoining controller).
  bool wait(std::chrono::seconds limit) {
    const auto end = Clock::now() + limit;
    std::unique_lock<std::mutex> lock(mutex_);
    std::uint32_t last_k = k_;
    while (!finished_) {
      if (cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished_; })) break;
      if (Clock::now() >= end) return false;
      if (k_ == last_k) {
        ++resends_;
        publish(k_, ~answered_ & all_);
      }
      last_k = k_;
    }
    return true;
  }
  std::uint32_t resends() const { return resends_; }
  void finish() {
    for (int i = 0; i < n_; ++i) {
      state_.joint(static_cast<std::uint16_t>(i + 1));
      state_.step(kLastStep);
      writers_[static_cast<std::size_t>(i)]->write(&state_);
    }
  }
  double seconds() const { return std::chrono::duration<double>(end_ - begin_).count(); }
  std::uint32_t steps_done() const { return k_; }

 private:
  void publish(std::uint32_t k, std::uint32_t joints) {
    for (int i = 0; i < n_; ++i) {
      if ((joints & (1u << i)) == 0) continue;
      state_.joint(static_cast<std::uint16_t>(i + 1));
      state_.run_id(0x600dULL);
      state_.step(k);
      state_.q(0.001 * k);
      state_.qdot(0.1);
      writers_[static_cast<std::size_t>(i)]->write(&state_);
    }
  }
  std::vector<fdds::DataWriter*> writers_;
  const std::uint32_t steps_;
  const int n_;
  const std::uint32_t all_ = (n_ >= 32 ? ~0u : (1u << n_) - 1u);  // one bit per joint
  std::atomic<std::uint32_t> k_{0};
  std::uint32_t answered_ = 0;  // joints that answered step k_, under mutex_
  std::uint32_t resends_ = 0;   // under mutex_
  ddsfloor::State state_;       // written under mutex_ (or before the first command)
  std::mutex mutex_;
  std::condition_variable cv_;
  bool finished_ = false;
  Clock::time_point begin_, end_;
};

int run_plant(int domain, const std::string& transport, int joints, std::uint32_t steps,
              int timeout_s, bool waitset, bool recorder) {
  const bool udp = transport == "udp";
  const auto [p, state_topic, command_topic] =
      make_floor_participant(domain, transport, "floor-plant");
  std::vector<fdds::DataWriter*> writers;
  for (int j = 1; j <= joints; ++j) {
    auto* pub = p->create_publisher(in_partition<fdds::PublisherQos>(partition(j)));
    writers.push_back(pub->create_datawriter(state_topic, writer_qos(true, udp)));
    if (writers.back() == nullptr) throw std::runtime_error("cannot create a state writer");
  }
  PlantLoop loop(writers, steps);
  std::vector<fdds::DataReader*> readers;
  for (int j = 1; j <= joints; ++j) {
    auto* sub = p->create_subscriber(in_partition<fdds::SubscriberQos>(partition(j)));
    readers.push_back(
        sub->create_datareader(command_topic, reader_qos(udp), waitset ? nullptr : &loop));
    if (readers.back() == nullptr) throw std::runtime_error("cannot create a command reader");
  }
  for (auto* w : writers) {
    if (!wait_matched(w, recorder ? 2 : 1, std::chrono::seconds(timeout_s))) {
      std::fprintf(stderr, "armloop-bench-dds-floor: a controller never matched\n");
      return 1;
    }
  }
  // The controllers' command writers must have matched our readers too.
  const auto end = Clock::now() + std::chrono::seconds(timeout_s);
  for (auto* r : readers) {
    fdds::SubscriptionMatchedStatus s;
    for (r->get_subscription_matched_status(s); s.current_count < 1;
         r->get_subscription_matched_status(s)) {
      if (Clock::now() >= end) {
        std::fprintf(stderr, "armloop-bench-dds-floor: a controller's writer never matched\n");
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  loop.start();
  bool ok = true;
  if (waitset) {
    ok = loop.run_waitset(readers, std::chrono::seconds(timeout_s));
  } else {
    ok = loop.wait(std::chrono::seconds(timeout_s));
  }
  loop.finish();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let "done" reach them
  for (auto* r : readers) r->set_listener(nullptr);
  if (!ok) {
    std::fprintf(stderr, "armloop-bench-dds-floor: stalled at step %u of %u\n", loop.steps_done(),
                 steps);
  } else {
    std::printf(
        "{\"transport\": \"%s\", \"pattern\": \"%s\", \"recorder\": %s, \"joints\": %d, "
        "\"steps\": %u, \"seconds\": %.4f, \"steps_per_s\": %.1f, \"resends\": %u}\n",
        transport.c_str(), waitset ? "waitset" : "listener", recorder ? "true" : "false", joints,
        steps, loop.seconds(), static_cast<double>(steps - 1) / loop.seconds(), loop.resends());
  }
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The middleware floor: armloop's lockstep exchange in plain Fast DDS"};
  std::string role, transport = "default", pattern = "listener";
  bool recorder = false;
  int domain = 0, joint = 1, joints = 2, timeout_s = 60;
  std::uint32_t steps = 20000;
  app.add_option("--role", role, "plant or controller")
      ->required()
      ->check(CLI::IsMember({"plant", "controller", "recorder"}));
  app.add_option("--transport", transport, "default (shared memory + UDPv4) or udp")
      ->check(CLI::IsMember({"default", "udp"}))
      ->capture_default_str();
  app.add_option("--pattern", pattern,
                 "listener (step inside the DataReader listener: the floor) or waitset (a thread "
                 "waits and steps: for comparison)")
      ->check(CLI::IsMember({"listener", "waitset"}))
      ->capture_default_str();
  app.add_flag("--recorder", recorder,
               "plant: wait for a recorder process (--role recorder) as well, and send to it");
  app.add_option("--domain", domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--joint", joint, "controller: its joint")->check(CLI::Range(1, 16));
  app.add_option("--joints", joints, "plant, recorder: how many controllers")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  app.add_option("--steps", steps, "plant: lockstep steps to run (steps 1.. are timed)")
      ->check(CLI::Range(2u, 10000000u))
      ->capture_default_str();
  app.add_option("--timeout-s", timeout_s, "give up after this long")
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const bool waitset = pattern == "waitset";
    if (role == "recorder") return run_recorder(domain, transport, joints, timeout_s);
    return role == "plant"
               ? run_plant(domain, transport, joints, steps, timeout_s, waitset, recorder)
               : run_controller(domain, transport, joint, timeout_s, waitset);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop-bench-dds-floor: %s\n", e.what());
    return 1;
  }
}
