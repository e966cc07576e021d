#include "supervisor/monitor.h"

#include <unistd.h>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/errors.h"
#include "common/stop_signal.h"
#include "controller_service/joint_inputs.h"
#include "idl/armloopPubSubTypes.h"
#include "supervisor/record_row.h"
#include "supervisor/run_config.h"
#include "supervisor/sample_text.h"

namespace armloop::supervisor {

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// Never slows a writer down: best effort, newest samples kept.
fdds::DataReaderQos watch_qos() {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1000;
  return qos;
}

template <class T>
int joint_of(const T&) {
  return 0;
}
int joint_of(const msg::JointState& s) { return s.joint(); }
int joint_of(const msg::JointCommand& s) { return s.joint(); }
int joint_of(const msg::JointCheckpoint& s) { return s.joint(); }

template <class PubSubType, class T>
int echo(dds::Participant& p, const char* topic, const fdds::DataReaderQos& qos,
         const MonitorOptions& o) {
  // Joint states and commands are in one partition per joint: watch them all.
  const std::string t = topic;
  fdds::DataReader* reader =
      t == dds::kCommandTopic || t == dds::kJointStateTopic
          ? p.reader(p.topic<PubSubType>(topic), qos, dds::kEveryJointPartition)
          : p.reader(p.topic<PubSubType>(topic), qos);
  const auto end = Clock::now() + std::chrono::duration<double>(o.duration_s);
  long printed = 0;
  T sample;
  while (!stop_requested() && (o.duration_s <= 0 || Clock::now() < end)) {
    reader->wait_for_unread_message({0, 100000000});
    while (dds::take_valid(reader, sample)) {
      if (o.joint != 0 && joint_of(sample) != o.joint) continue;
      std::printf("%s\n", sample_text(sample).c_str());
      if (o.count > 0 && ++printed >= o.count) {
        std::fflush(stdout);
        return 0;
      }
    }
    std::fflush(stdout);
  }
  return o.count > 0 ? 1 : 0;  // asked for a count and did not get it
}

}  // namespace

int echo_command(const std::string& topic, const MonitorOptions& o) {
  dds::Participant p(o.domain, o.profile, "armloop-echo");
  const auto durable = dds::durable_reader_qos();
  if (topic == "plant_state")
    return echo<msg::PlantStatePubSubType, msg::PlantState>(p, dds::kPlantStateTopic, watch_qos(),
                                                            o);
  if (topic == "joint_state")
    return echo<msg::JointStatePubSubType, msg::JointState>(p, dds::kJointStateTopic, watch_qos(),
                                                            o);
  if (topic == "joint_command")
    return echo<msg::JointCommandPubSubType, msg::JointCommand>(p, dds::kCommandTopic, watch_qos(),
                                                                o);
  if (topic == "loop_statistics")
    return echo<msg::LoopStatisticsPubSubType, msg::LoopStatistics>(p, dds::kLoopStatisticsTopic,
                                                                    watch_qos(), o);
  if (topic == "status")
    return echo<msg::ParticipantStatusPubSubType, msg::ParticipantStatus>(
        p, dds::kStatusTopic, dds::status_reader_qos(), o);
  if (topic == "events")
    return echo<msg::ScenarioEventPubSubType, msg::ScenarioEvent>(p, dds::kEventTopic,
                                                                  dds::event_reader_qos(), o);
  if (topic == "scenario")
    return echo<msg::RunScenarioPubSubType, msg::RunScenario>(p, dds::kScenarioTopic, durable, o);
  if (topic == "checkpoint")
    return echo<msg::JointCheckpointPubSubType, msg::JointCheckpoint>(p, dds::kCheckpointTopic,
                                                                      durable, o);
  throw ConfigError("unknown topic '" + topic +
                    "' (plant_state, joint_state, joint_command, status, events, "
                    "loop_statistics, scenario, checkpoint)");
}

namespace {

// Per topic: samples in the current window, and gaps in the step sequence (per joint).
struct TopicWatch {
  std::uint64_t window = 0, total = 0, gaps = 0;
  std::map<int, std::uint64_t> last_step;
  void add(int joint, std::uint64_t step) {
    ++window;
    ++total;
    const auto it = last_step.find(joint);
    if (it != last_step.end() && step > it->second + 1) gaps += step - it->second - 1;
    last_step[joint] = step;
  }
};

struct JointView {
  double error = 0, torque = 0, k1 = 0, k2 = 0, k3 = 0;
  bool adapt = false, have_state = false, have_command = false, have_diag = false;
};

// What top reads: the durable scenario and the status, the plant's state, the commands of every
// joint's partition, the loop statistics.
struct TopReaders {
  fdds::DataReader* scenario = nullptr;
  fdds::DataReader* status = nullptr;
  fdds::DataReader* state = nullptr;
  fdds::DataReader* command = nullptr;
  fdds::DataReader* stats = nullptr;
};

TopReaders open_top_readers(dds::Participant& p) {
  TopReaders r;
  r.scenario =
      p.reader(p.topic<msg::RunScenarioPubSubType>(dds::kScenarioTopic), dds::durable_reader_qos());
  r.status = p.reader(p.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                      dds::status_reader_qos());
  r.state = p.reader(p.topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic), watch_qos());
  r.command = p.reader(p.topic<msg::JointCommandPubSubType>(dds::kCommandTopic), watch_qos(),
                       dds::kEveryJointPartition);
  r.stats =
      p.reader(p.topic<msg::LoopStatisticsPubSubType>(dds::kLoopStatisticsTopic), watch_qos());
  return r;
}

// What top shows: the newest of every sample, the topics' counts.
struct TopView {
  std::optional<msg::RunScenario> scenario;
  std::optional<RunConfig> cfg;
  std::map<std::string, msg::ParticipantStatus> peers;
  std::map<std::string, TopicWatch> topics;
  std::map<int, JointView> joints;
  std::optional<msg::LoopStatistics> stats;
  std::uint32_t hold_mask = 0;
  controller::ArmSignals arm;  // scratch: the reference at a state's step
  JointVector q_d_next;
};

void take_scenarios(fdds::DataReader* r, TopView& v) {
  msg::RunScenario sc;
  while (dds::take_valid(r, sc)) {
    v.scenario = sc;
    try {
      v.cfg = parse_scenario(
          sc.scenario_text(), sc.source_path(),
          sc.seed_override() ? std::optional<std::uint64_t>(sc.seed()) : std::nullopt, nullptr,
          GainCheckOnLoad::kSkip);  // the bench's own supervisor checked it
    } catch (const std::exception&) {
      v.cfg.reset();  // shown without the error column
    }
  }
}

// The plant's states: the safe-hold mask, and each joint's error against the reference of the
// published scenario.
void take_states(fdds::DataReader* r, TopView& v) {
  msg::PlantState ps;
  while (dds::take_valid(r, ps)) {
    v.topics[dds::kPlantStateTopic].add(0, ps.step());
    v.hold_mask = ps.safe_hold_mask();
    if (v.cfg && ps.run_id() == v.scenario->run_id() && ps.joint_count() == v.cfg->joint_count()) {
      controller::sample_reference(*v.cfg, ps.step(), v.arm, v.q_d_next);
      for (int j = 0; j < v.cfg->joint_count(); ++j) {
        v.joints[j + 1].error = ps.q_true()[static_cast<std::size_t>(j)] - v.arm.q_d[j];
        v.joints[j + 1].have_state = true;
      }
    }
  }
}

void take_commands(fdds::DataReader* r, TopView& v) {
  msg::JointCommand c;
  while (dds::take_valid(r, c)) {
    v.topics[dds::kCommandTopic].add(c.joint(), c.step());
    JointView& j = v.joints[c.joint()];
    j.torque = c.torque();
    j.have_command = true;
    const msg::StepDiagnostics& d = c.diagnostics();
    j.k1 = d.k1();
    j.k2 = d.k2();
    j.k3 = d.k3();
    j.adapt = d.adaptation_active();
    j.have_diag = true;
  }
}

void take_samples(const TopReaders& r, TopView& v) {
  take_scenarios(r.scenario, v);
  msg::ParticipantStatus st;
  while (dds::take_valid(r.status, st)) v.peers[st.participant().to_string()] = st;
  take_states(r.state, v);
  take_commands(r.command, v);
  msg::LoopStatistics ls;
  while (dds::take_valid(r.stats, ls)) {
    v.topics[dds::kLoopStatisticsTopic].add(0, 0);
    if (ls.participant() == "plant") v.stats = ls;
  }
}

void render_header(const TopView& v, int domain, std::ostringstream& out) {
  out << "armloop top — domain " << domain;
  if (v.scenario) {
    out << " — run " << hex_id(v.scenario->run_id()) << " (" << (v.cfg ? v.cfg->name : "?") << ", "
        << v.scenario->mode() << ", " << (v.cfg ? std::to_string(v.cfg->joint_count()) : "?")
        << " joints)";
  } else {
    out << " — no scenario published";
  }
  out << "\n";
  // Progress: the plant's newest state (the run's step and simulated time).
  const auto it = v.topics.find(dds::kPlantStateTopic);
  if (v.cfg && it != v.topics.end() && !it->second.last_step.empty()) {
    const std::uint64_t k = it->second.last_step.begin()->second;
    const std::uint64_t n = v.cfg->steps;
    char line[160];
    std::snprintf(line, sizeof line, "step %llu/%llu (%.0f %%), t = %.2f of %.2f s\n",
                  static_cast<unsigned long long>(k), static_cast<unsigned long long>(n),
                  n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : 0.0,
                  static_cast<double>(k) * v.cfg->dt(), static_cast<double>(n) * v.cfg->dt());
    out << line;
  }
  out << "\n";
}

// A participant's step while it runs: the plant's newest state, a controller's newest command
// (its status carries a step only when it ends).
std::uint64_t live_step(const TopView& v, const std::string& name,
                        const msg::ParticipantStatus& s) {
  const auto newest = [&](const char* topic, int joint) -> std::optional<std::uint64_t> {
    const auto t = v.topics.find(topic);
    if (t == v.topics.end()) return std::nullopt;
    const auto j = t->second.last_step.find(joint);
    if (j == t->second.last_step.end()) return std::nullopt;
    return j->second;
  };
  if (s.state() != msg::PARTICIPANT_RUNNING) return s.step();
  std::optional<std::uint64_t> k;
  if (name == "plant") k = newest(dds::kPlantStateTopic, 0);
  const std::string prefix = "controller-";
  if (name.rfind(prefix, 0) == 0)
    k = newest(dds::kCommandTopic, std::atoi(name.c_str() + prefix.size()));
  return k.value_or(s.step());
}

void render_participants(const TopView& v, std::ostringstream& out) {
  char line[640];
  std::snprintf(line, sizeof line, "%-14s %-12s %8s %-9s %8s %9s  %s\n", "participant", "host",
                "pid", "state", "step", "startup", "message");
  out << line;
  for (const auto& [name, s] : v.peers) {
    std::snprintf(line, sizeof line, "%-14s %-12s %8u %-9s %8llu %7.2f s  %s\n", name.c_str(),
                  s.host().c_str(), s.pid(), dds::state_name(s.state()).c_str(),
                  static_cast<unsigned long long>(live_step(v, name, s)), s.startup_s(),
                  s.message().c_str());
    out << line;
  }
  out << "\n";
}

// Per topic its rate over the frame, samples and gaps so far; then the plant's loop statistics.
void render_topics(const TopView& v, double elapsed, std::ostringstream& out) {
  char line[640];
  std::snprintf(line, sizeof line, "%-26s %12s %10s %8s\n", "topic", "rate [1/s]", "samples",
                "gaps");
  out << line;
  for (const char* t : {dds::kPlantStateTopic, dds::kCommandTopic, dds::kLoopStatisticsTopic}) {
    static const TopicWatch kNone;
    const auto it = v.topics.find(t);
    const TopicWatch& w = it == v.topics.end() ? kNone : it->second;
    std::snprintf(line, sizeof line, "%-26s %12.1f %10llu %8llu\n", t,
                  static_cast<double>(w.window) / elapsed, static_cast<unsigned long long>(w.total),
                  static_cast<unsigned long long>(w.gaps));
    out << line;
  }
  if (v.stats) {
    const msg::LoopStatistics& s = *v.stats;
    // Two lines of under 80 columns (one wrapped at 140).
    std::snprintf(line, sizeof line,
                  "\nloop (plant, last %.1f s): latency p50 %.0f us  p99 %.0f us  max %.0f us\n"
                  "  period %.1f +- %.1f us (max %.0f); missed deadlines %u; soft timeouts %u\n",
                  s.window_s(), s.latency_p50_us(), s.latency_p99_us(), s.latency_max_us(),
                  s.period_mean_us(), s.period_stddev_us(), s.period_max_us(), s.missed_deadlines(),
                  s.soft_timeouts());
    out << line;
  }
  out << "\n";
}

void render_joints(const TopView& v, std::ostringstream& out) {
  char line[640];
  std::snprintf(line, sizeof line, "%5s %12s %12s %12s %12s %12s %6s %5s\n", "joint",
                "error [mrad]", "torque [N·m]", "K1", "K2", "K3", "adapt", "hold");
  out << line;
  for (const auto& [j, jv] : v.joints) {
    std::snprintf(line, sizeof line, "%5d %12s %12s %12s %12s %12s %6s %5s\n", j,
                  jv.have_state ? std::to_string(1e3 * jv.error).substr(0, 10).c_str() : "-",
                  jv.have_command ? std::to_string(jv.torque).substr(0, 10).c_str() : "-",
                  jv.have_diag ? std::to_string(jv.k1).substr(0, 10).c_str() : "-",
                  jv.have_diag ? std::to_string(jv.k2).substr(0, 10).c_str() : "-",
                  jv.have_diag ? std::to_string(jv.k3).substr(0, 10).c_str() : "-",
                  jv.have_diag ? (jv.adapt ? "on" : "off") : "-",
                  (v.hold_mask >> (j - 1)) & 1u ? "yes" : "no");
    out << line;
  }
}

// One frame: on a terminal it first clears the screen.
std::string render_top(const TopView& v, int domain, double elapsed, bool tty) {
  std::ostringstream out;
  if (tty) out << "\x1b[H\x1b[2J";
  render_header(v, domain, out);
  render_participants(v, out);
  render_topics(v, elapsed, out);
  render_joints(v, out);
  return out.str();
}

}  // namespace

int top_command(const MonitorOptions& o) {
  dds::Participant p(o.domain, o.profile, "armloop-top");
  const TopReaders readers = open_top_readers(p);
  TopView view;
  const bool tty = isatty(fileno(stdout)) != 0 && !o.once;
  const double frame_s = o.once ? (o.duration_s > 0 ? o.duration_s : 1.5) : 1.0;

  if (o.once) {
    // A snapshot measures rates: start once the plant's state stream is matched (bounded). No
    // bench at all (no scenario, no status, no state within the bound) is said, exit 1: empty
    // tables read as a bench with nothing in it.
    const bool matched =
        dds::wait_until([&] { return dds::subscription_matches(readers.state) > 0; },
                        [] { return stop_requested(); }, std::chrono::seconds(3));
    take_samples(readers, view);
    if (!matched && !view.scenario && view.peers.empty()) {
      std::fprintf(stderr,
                   "armloop top: no armloop bench on domain %d (nothing published in 3 s)\n",
                   o.domain);
      return 1;
    }
  }
  while (!stop_requested()) {
    const auto frame_start = Clock::now();
    for (auto& [name, t] : view.topics) t.window = 0;
    while (Clock::now() - frame_start < std::chrono::duration<double>(frame_s) &&
           !stop_requested()) {
      readers.state->wait_for_unread_message({0, 20000000});
      take_samples(readers, view);
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - frame_start).count();
    std::fputs(render_top(view, o.domain, elapsed, tty).c_str(), stdout);
    std::fflush(stdout);
    if (o.once) break;
  }
  return 0;
}

}  // namespace armloop::supervisor
