// armloop-fault-injector: a separate DDS participant that attacks a running bench's command topic
// (scenario faults.script corrupt_commands, started by the launcher; docs/faults.md; the
// adversarial case of tests/supervisor/distributed_test.sh). It waits for the run's scenario and
// for the plant to be stepping, then writes --count JointCommands cycling through every kind of bad
// sample: another run's id, joint 0 and 17, NaN, ±Inf, 1e300 N·m, a step far in the future, an
// old step — all from its own writer, which does not own any joint (so a sample that is right in
// every other way is a second writer's). Prints what it sent, by kind, as JSON.
#include <fastdds/dds/publisher/DataWriter.hpp>

#include <chrono>
#include <cstdio>
#include <limits>
#include <thread>

#include "common/cli.h"
#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/stop_signal.h"
#include "idl/armloopPubSubTypes.h"

int main(int argc, char** argv) {
  using namespace armloop;
  namespace fdds = eprosima::fastdds::dds;
  CLI::App app{
      "armloop-fault-injector: bad JointCommands against a running bench, to prove that none is "
      "applied (the plant counts each under its reason)"};
  std::string log_level = "warn", profile = "default";
  int domain = 0, joint = 2;
  long count = 10000;
  cli::add_common_flags(app, ARMLOOP_VERSION, log_level);
  cli::add_dds_flags(app, domain, profile);
  app.add_option("--count", count, "Samples to write")->check(CLI::PositiveNumber);
  int as_joint = 0;
  app.add_option("--joint", joint, "The joint to attack (its command partition)")
      ->check(CLI::Range(1, 16));
  app.add_option("--as-joint", as_joint,
                 "The joint field to write (default: --joint); another joint's is a second "
                 "writer's command to the plant")
      ->check(CLI::Range(1, 16));
  double rate_hz = 0;
  app.add_option("--rate-hz", rate_hz,
                 "Samples per second, evenly spaced (0: as fast as the writer takes them; a "
                 "flood overflows the receivers' buffers and stalls the loop, docs/faults.md)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  return cli::run_service("armloop-fault-injector", [&] {
    armloop::dds::Participant p(domain, profile, "armloop-fault-injector");
    auto* scenario_r = p.reader(p.topic<msg::RunScenarioPubSubType>(armloop::dds::kScenarioTopic),
                                armloop::dds::durable_reader_qos());
    fdds::DataReaderQos watch = armloop::dds::loop_reader_qos(false);
    watch.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    auto* state_r =
        p.reader(p.topic<msg::PlantStatePubSubType>(armloop::dds::kPlantStateTopic), watch);
    fdds::DataWriterQos wq = armloop::dds::loop_writer_qos();
    wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;  // every sample reaches the plant
    // In the attacked joint's partition, where its plant reader listens (an identity without
    // the grant for that partition cannot even create this writer).
    auto* writer = p.writer(p.topic<msg::JointCommandPubSubType>(armloop::dds::kCommandTopic), wq,
                            armloop::dds::joint_partition(joint));

    msg::RunScenario sc;
    if (!armloop::dds::wait_until([&] { return armloop::dds::take_valid(scenario_r, sc); },
                                  [] { return stop_requested(); }, std::chrono::seconds(30))) {
      std::fprintf(stderr, "injector: no scenario\n");
      return 1;
    }
    msg::PlantState st;
    std::uint32_t k = 0;
    if (!armloop::dds::wait_until(
            [&] {
              while (armloop::dds::take_valid(state_r, st)) {
                if (st.run_id() == sc.run_id()) k = st.step();
              }
              return k >= 20;
            },
            [] { return stop_requested(); }, std::chrono::seconds(30))) {
      std::fprintf(stderr, "injector: the plant is not stepping\n");
      return 1;
    }
    long sent[8] = {};
    msg::JointCommand c;
    c.controller_run_id(0xbad);
    const auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < count && !stop_requested(); ++i) {
      if (rate_hz > 0) {
        std::this_thread::sleep_until(
            start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(static_cast<double>(i) / rate_hz)));
      }
      while (armloop::dds::take_valid(state_r, st)) {
        if (st.run_id() == sc.run_id()) k = st.step();
      }
      const int kind = static_cast<int>(i % 8);
      c.run_id(sc.run_id());
      c.joint(static_cast<std::uint16_t>(as_joint != 0 ? as_joint : joint));
      c.step(k);
      c.torque(1.0);
      switch (kind) {
        case 0:
          c.run_id(sc.run_id() + 1);
          break;
        case 1:
          c.joint(0);
          break;
        case 2:
          c.torque(std::numeric_limits<double>::quiet_NaN());
          break;
        case 3:
          c.torque(i % 16 == 3 ? std::numeric_limits<double>::infinity()
                               : -std::numeric_limits<double>::infinity());
          break;
        case 4:
          c.torque(1e300);
          break;
        case 5:
          c.step(k + 1000000);
          break;
        case 6:
          break;  // current-looking step from a writer that owns nothing
        case 7:
          c.joint(17);
          break;
      }
      while (writer->write(&c) != true) {  // keep-all: wait while the history is full
        if (stop_requested()) return 1;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      ++sent[kind];
    }
    writer->wait_for_acknowledgments(armloop::dds::to_duration(std::chrono::seconds(10)));
    long by[6] = {sent[0], sent[1] + sent[7], sent[2] + sent[3], sent[4], sent[5], sent[6]};
    std::printf(
        "{\"wrong_run\": %ld, \"joint\": %ld, \"non_finite\": %ld, \"over_limit\": %ld, "
        "\"future\": %ld, \"stale_or_foreign\": %ld, \"total\": %ld}\n",
        by[0], by[1], by[2], by[3], by[4], by[5], count);
    return 0;
  });
}
