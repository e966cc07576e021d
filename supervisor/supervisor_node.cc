#include "supervisor/supervisor_node.h"

#include <spdlog/spdlog.h>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/errors.h"
#include "common/stop_signal.h"
#include "controller_service/controller_setup.h"
#include "controller_service/weights_io.h"
#include "supervisor/fault_report.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_report.h"
#include "supervisor/run_writer.h"
#include "supervisor/step_recorder.h"

namespace armloop::supervisor {

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

// The recorder drains its readers this often during a run.
constexpr std::chrono::milliseconds kRecordBatch{10};

struct PeerStatus {
  msg::ParticipantStatus last;
  bool seen = false;
  bool vanished = false;  // its writer lost liveliness (the process is gone)
};

class SupervisorRun {
 public:
  SupervisorRun(const SupervisorOptions& o, RunConfig cfg, std::string scenario_text,
                std::vector<std::string> weights)
      : o_(o),
        cfg_(std::move(cfg)),
        text_(std::move(scenario_text)),
        weights_(std::move(weights)),
        n_(cfg_.joint_count()),
        p_(o.domain, o.profile, "armloop-supervisor"),
        status_(p_, "supervisor") {
    std::random_device rd;
    run_id_ = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
              static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
    RecorderSpec spec;
    spec.steps = cfg_.steps;
    spec.joints = n_;
    spec.dt = cfg_.dt();
    spec.loss_after_steps = cfg_.plant.safe_hold.loss_after_steps;
    spec.torque_limit = cfg_.torque_limit;
    spec.run_id = run_id_;
    recorder_ = std::make_unique<StepRecorder>(spec);  // every step's storage, allocated once
    scenario_writer_ = p_.writer(p_.topic<msg::RunScenarioPubSubType>(dds::kScenarioTopic),
                                 dds::durable_writer_qos());
    event_writer_ = p_.writer(p_.topic<msg::ScenarioEventPubSubType>(dds::kEventTopic),
                              dds::event_writer_qos());
    status_reader_ = p_.reader(p_.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                               dds::status_reader_qos());
    status_watch_ = std::make_unique<dds::StatusWatch>(status_reader_);
    state_reader_ = p_.reader(p_.topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic),
                              dds::loop_reader_qos(true));
    command_reader_ = p_.reader(p_.topic<msg::JointCommandPubSubType>(dds::kCommandTopic),
                                dds::loop_reader_qos(true), dds::kEveryJointPartition);
    checkpoint_reader_ = p_.reader(p_.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointTopic),
                                   dds::durable_reader_qos());
    store_writer_ = p_.writer(p_.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointStoreTopic),
                              dds::durable_writer_qos());
    stats_reader_ = p_.reader(p_.topic<msg::LoopStatisticsPubSubType>(dds::kLoopStatisticsTopic),
                              dds::loop_reader_qos(true));
  }

  int run() {
    const auto start = Clock::now();
    publish_scenario();
    std::string why;
    if (!wait_ready(why)) return finish_failed(why);
    status_.publish(msg::PARTICIPANT_RUNNING, run_id_);
    running_ = true;
    publish_events();
    const auto run_start = Clock::now();
    first_step_s_ = std::chrono::duration<double>(run_start - cli::process_start()).count();
    spdlog::info("supervisor: run {:016x} started ({} steps, {})", run_id_, cfg_.steps, o_.mode);
    const bool ok = record(why);
    const double wall = std::chrono::duration<double>(Clock::now() - run_start).count();
    publish_event(msg::EVENT_RUN_STOP, cfg_.steps, 0.0);
    collect_checkpoints();
    const int rc = write(wall, ok ? "" : why);
    spdlog::debug("supervisor: total {:.2f} s",
                  std::chrono::duration<double>(Clock::now() - start).count());
    return rc;
  }

 private:
  std::string who(int i) const { return i == 0 ? "plant" : "controller-" + std::to_string(i); }

  void publish_scenario() {
    msg::RunScenario s;
    s.run_id(run_id_);
    s.mode(o_.mode);
    s.source_path(o_.scenario_path);
    s.scenario_text(text_);
    s.seed_override(o_.seed.has_value());
    s.seed(o_.seed.value_or(0));
    s.weights_text(weights_);
    scenario_writer_->write(&s);
  }

  void publish_event(msg::EventKind kind, std::uint64_t step, double value) {
    msg::ScenarioEvent e;
    e.run_id(run_id_);
    e.event_id(++event_id_);
    e.kind(kind);
    e.effective_step(static_cast<std::uint32_t>(step));
    e.value(value);
    e.joint(0);
    event_writer_->write(&e);
  }

  // The scenario's events, each with its effective step, then the start (same writer, reliable,
  // in order: the plant holds every event before it sees the start).
  void publish_events() {
    for (const EventSpec& e : cfg_.plant.events) {
      publish_event(msg::EVENT_PAYLOAD_MASS, e.step, e.value);
      events_.push_back({e.step, static_cast<double>(e.step) * cfg_.dt(), "payload", e.value, 0});
    }
    // The plant it starts with: a plant process started again later refuses to join.
    const auto plant = peers_.find("plant");
    plant_instance_ = plant == peers_.end() ? 0 : plant->second.last.instance();
    publish_event(msg::EVENT_RUN_START, 0, static_cast<double>(plant_instance_));
  }

  // Takes status samples; records who is where, and who vanished (liveliness lost).
  void poll_status() {
    msg::ParticipantStatus s;
    dds::StatusWatch::Gone gone;
    while (status_watch_->next(s, gone)) {
      if (!gone.empty()) {
        if (running_ && gone.name == "plant" && gone.instance != plant_instance_) continue;
        auto it = peers_.find(gone.name);
        if (it != peers_.end() && it->second.last.instance() == gone.instance) {
          it->second.vanished = true;
        }
        continue;
      }
      if (s.run_id() != run_id_ && s.state() != msg::PARTICIPANT_STARTING) continue;
      const std::string name = s.participant().to_string();
      // Once the run is on, "plant" is the process it started with; another one (started again)
      // refuses to join by itself and must not stand for it here.
      if (running_ && name == "plant" && s.instance() != plant_instance_) {
        spdlog::warn("supervisor: a second plant process (pid {}) showed up; the run keeps pid {}",
                     s.pid(), peers_["plant"].last.pid());
        continue;
      }
      PeerStatus& peer = peers_[name];
      peer.last = s;
      peer.seen = true;
      peer.vanished = false;
    }
  }

  // A peer that failed or vanished, named with its message; "" if none. While the run is on and
  // the scenario holds lost joints (faults.on_loss: hold), a controller's loss is a fault the
  // plant contains and the record shows, not the end of the run.
  std::string peer_problem() const {
    for (int i = 0; i <= n_; ++i) {
      if (i > 0 && running_ && cfg_.plant.tolerates_loss()) continue;
      const auto it = peers_.find(who(i));
      if (it == peers_.end()) continue;
      const PeerStatus& p = it->second;
      if (p.vanished && p.last.state() != msg::PARTICIPANT_DONE) {
        return who(i) + " vanished (no liveliness for " +
               std::to_string(dds::kStatusLease.count()) + " ms) in state " +
               dds::state_name(p.last.state());
      }
      if (p.last.state() == msg::PARTICIPANT_FAILED && p.last.run_id() == run_id_) {
        return who(i) + " failed: " + p.last.message().to_string();
      }
    }
    return "";
  }

  bool wait_ready(std::string& why) {
    const auto ready = [&](int i) {
      const auto it = peers_.find(who(i));
      return it != peers_.end() && it->second.last.run_id() == run_id_ &&
             it->second.last.state() == msg::PARTICIPANT_READY;
    };
    const bool ok = dds::wait_until(
        [&] {
          poll_status();
          if (!peer_problem().empty()) return true;
          for (int i = 0; i <= n_; ++i) {
            if (!ready(i)) return false;
          }
          return true;
        },
        [] { return stop_requested(); }, o_.ready_timeout);
    why = peer_problem();
    if (ok && why.empty()) return true;
    if (!why.empty()) return false;
    if (stop_requested()) {
      why = "stopped before the run started";
      return false;
    }
    std::string missing;
    for (int i = 0; i <= n_; ++i) {
      if (ready(i)) continue;
      const auto it = peers_.find(who(i));
      missing += (missing.empty() ? "" : ", ") + who(i) + " (" +
                 (it == peers_.end() ? std::string("never seen")
                                     : dds::state_name(it->second.last.state())) +
                 ")";
    }
    why = "not ready within " + std::to_string(o_.ready_timeout.count() / 1000) + " s: " + missing +
          " on domain " + std::to_string(o_.domain);
    return false;
  }

  // Drains the loop readers into the recorder (step_recorder.h); true if anything arrived.
  bool drain() {
    bool any = false;
    while (dds::take_valid(state_reader_, state_)) {
      any = true;
      recorder_->take_state(state_);
    }
    fdds::SampleInfo info;
    while (command_reader_->take_next_sample(&command_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      any = true;
      recorder_->take_command(command_, dds::writer_id(info.publication_handle));
    }
    msg::LoopStatistics st;
    while (dds::take_valid(stats_reader_, st)) recorder_->take_statistics(st);
    take_checkpoints();
    return any;
  }

  // Keeps each joint's latest checkpoint and serves it on the durable store topic, so that it
  // outlives the controller that wrote it (a restarted controller resumes from it).
  void take_checkpoints() {
    while (dds::take_valid(checkpoint_reader_, checkpoint_)) {
      if (checkpoint_.run_id() != run_id_ || checkpoint_.joint() < 1 || checkpoint_.joint() > n_) {
        continue;
      }
      if (!checkpoint_.checkpoint_text().empty()) {
        checkpoints_[checkpoint_.joint() - 1] = checkpoint_.checkpoint_text();
      }
      store_writer_->write(&checkpoint_);
    }
  }

  // Receives until the plant is done and every sample is in (or the run failed).
  bool record(std::string& why) {
    auto last_sample = Clock::now();
    std::uint64_t next_progress = cfg_.steps / 10;
    const bool tty = isatty(fileno(stderr)) != 0;
    while (true) {
      // In batches: the recorder is off the loop's critical path, and waking for each of the
      // 1 + 2n samples of a step (then) took CPU from the plant and the controllers (2 cores, 4
      // processes; docs/performance.md). The readers keep every sample meanwhile.
      std::this_thread::sleep_for(kRecordBatch);
      if (drain()) last_sample = Clock::now();
      poll_status();
      const std::uint64_t recorded = recorder_->advance();
      while (next_progress > 0 && recorded >= next_progress && next_progress <= cfg_.steps) {
        if (tty) {
          std::fprintf(stderr, "\r[%3d%%] step %llu/%llu",
                       static_cast<int>(100 * next_progress / cfg_.steps),
                       static_cast<unsigned long long>(next_progress),
                       static_cast<unsigned long long>(cfg_.steps));
          if (next_progress >= cfg_.steps) std::fprintf(stderr, "\n");
        } else {
          spdlog::info("supervisor: step {}/{}", next_progress, cfg_.steps);
        }
        next_progress += std::max<std::uint64_t>(1, cfg_.steps / 10);
      }
      const auto plant = peers_.find("plant");
      const bool plant_done =
          plant != peers_.end() && plant->second.last.state() == msg::PARTICIPANT_DONE;
      if (plant_done && recorded >= cfg_.steps && recorder_->has_final_state()) return true;
      if (plant_done && Clock::now() - last_sample > std::chrono::seconds(2)) {
        why = "the plant finished but samples are missing, first at " + recorder_->first_missing();
        return false;
      }
      why = peer_problem();
      if (!why.empty()) {
        // Let what is already in flight arrive before giving up.
        drain();
        return false;
      }
      if (stop_requested()) {
        why = "stopped at step " + std::to_string(recorded);
        return false;
      }
      if (Clock::now() - last_sample > o_.stall_timeout) {
        why = "no sample for " + std::to_string(o_.stall_timeout.count() / 1000) + " s at step " +
              std::to_string(recorded);
        return false;
      }
    }
  }

  void collect_checkpoints() {
    // Each controller writes its checkpoint before it reports DONE; wait for those briefly.
    dds::wait_until(
        [&] {
          poll_status();
          for (int i = 1; i <= n_; ++i) {
            const auto it = peers_.find(who(i));
            if (it == peers_.end()) return false;
            const auto st = it->second.last.state();
            if (st != msg::PARTICIPANT_DONE && st != msg::PARTICIPANT_FAILED &&
                !it->second.vanished)
              return false;
          }
          return true;
        },
        [] { return false; }, std::chrono::seconds(5));
    take_checkpoints();
  }

  RunRecord take_record() {
    std::vector<std::string> labels;
    for (const auto& c : cfg_.controllers) labels.push_back(c.label());
    return recorder_->take_record(cfg_.reference, std::move(labels), events_);
  }

  RunTiming timing(double wall) const {
    RunTiming t;
    t.wall_time_s = wall;
    t.first_step_s = first_step_s_;
    t.steps_per_second = static_cast<double>(cfg_.steps) / wall;
    if (const auto& stats = recorder_->run_statistics(); stats) {
      LoopTiming l;
      l.latency_p50_us = stats->latency_p50_us();
      l.latency_p99_us = stats->latency_p99_us();
      l.latency_p999_us = stats->latency_p999_us();
      l.latency_max_us = stats->latency_max_us();
      l.jitter_p50_us = stats->jitter_p50_us();
      l.jitter_p99_us = stats->jitter_p99_us();
      l.jitter_p999_us = stats->jitter_p999_us();
      l.jitter_max_us = stats->jitter_max_us();
      l.period_mean_us = stats->period_mean_us();
      l.period_stddev_us = stats->period_stddev_us();
      l.period_max_us = stats->period_max_us();
      l.missed_deadlines = stats->missed_deadlines();
      l.soft_timeouts = stats->soft_timeouts();
      l.max_command_age_steps = stats->max_command_age();
      t.loop = l;
    }
    for (int i = 0; i <= n_; ++i) {
      const auto it = peers_.find(who(i));
      if (it == peers_.end()) continue;
      const auto& s = it->second.last;
      t.processes.push_back({who(i), s.host().to_string(), s.pid(), s.startup_s()});
    }
    return t;
  }

  int write(double wall, const std::string& failure) {
    const std::string dir = o_.out_dir.empty() ? "runs/" + cfg_.name : o_.out_dir;
    const RunRecord rec = take_record();  // the samples go: the run directory's writers need room
    const RunMetrics metrics = compute_metrics(cfg_, rec);
    const RunTiming t = timing(wall);
    try {
      write_run(dir, cfg_, o_.mode, rec, metrics, t);
      for (int i = 0; i < n_; ++i) {
        const std::string target =
            controller::weights_target(cfg_.controllers[static_cast<std::size_t>(i)], dir);
        if (target.empty()) continue;
        const auto it = checkpoints_.find(i);
        if (it == checkpoints_.end()) {
          spdlog::warn("supervisor: joint {}: no checkpoint received, {} not written", i + 1,
                       target);
          continue;
        }
        controller::write_weights_text(target, it->second);
      }
    } catch (const InputError& e) {
      spdlog::error("supervisor: {}", e.what());
      status_.publish(msg::PARTICIPANT_FAILED, run_id_, 0, e.what());
      return 1;
    }
    if (o_.figures) draw_figures(dir);
    print_summary(cfg_, metrics, t, dir);
    const bool complete = rec.samples_lost == 0 && rec.steps.size() == cfg_.steps;
    std::string unscripted;
    for (const FaultEntry& e : fault_entries(cfg_, rec)) {
      spdlog::warn(
          "supervisor: joint {} lost at step {} ({} periods after its newest command), "
          "back at step {}, hand-over torque step {}{}",
          e.joint, e.lost_step, e.detect_periods(),
          e.live_step ? std::to_string(*e.live_step) : std::string("never"),
          e.handover_jump ? fmt::format("{:.3g} N·m", *e.handover_jump) : std::string("unknown"),
          e.scripted ? "" : " (not scripted)");
      if (!e.scripted && unscripted.empty()) {
        unscripted = "joint " + std::to_string(e.joint) + " lost at step " +
                     std::to_string(e.lost_step) + " without a scripted fault";
      }
    }
    if (!unscripted.empty()) {
      // The plant contained it and the record shows it; faults.on_loss: end makes it fatal.
      std::fprintf(stderr, "armloop-supervisor: warning: %s (see summary.json faults)\n",
                   unscripted.c_str());
    }
    if (!failure.empty() || !complete) {
      const std::string why =
          failure.empty() ? std::to_string(rec.samples_lost) + " steps lost" : failure;
      std::fprintf(stderr, "armloop-supervisor: run incomplete: %s\n", why.c_str());
      status_.publish(msg::PARTICIPANT_FAILED, run_id_,
                      static_cast<std::uint32_t>(recorder_->recorded()), why);
      status_.flush();
      return 1;
    }
    status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(cfg_.steps));
    status_.flush();
    return 0;
  }

  int finish_failed(const std::string& why) {
    std::fprintf(stderr, "armloop-supervisor: %s\n", why.c_str());
    status_.publish(msg::PARTICIPANT_FAILED, run_id_, 0, why);
    publish_event(msg::EVENT_RUN_STOP, 0, 0.0);
    status_.flush();
    return 1;
  }

  SupervisorOptions o_;
  RunConfig cfg_;
  std::optional<double> first_step_s_;  // process start -> run start [s]
  std::string text_;
  std::vector<std::string> weights_;
  int n_;
  dds::Participant p_;
  dds::StatusPublisher status_;
  std::uint64_t run_id_ = 0;
  std::uint64_t event_id_ = 0;
  fdds::DataWriter* scenario_writer_ = nullptr;
  fdds::DataWriter* event_writer_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  fdds::DataReader* state_reader_ = nullptr;
  fdds::DataReader* command_reader_ = nullptr;
  fdds::DataReader* checkpoint_reader_ = nullptr;
  fdds::DataWriter* store_writer_ = nullptr;
  msg::JointCheckpoint checkpoint_;
  bool running_ = false;
  std::uint64_t plant_instance_ = 0;  // ParticipantStatus.instance of the run's plant
  fdds::DataReader* stats_reader_ = nullptr;
  std::unique_ptr<StepRecorder> recorder_;  // samples -> the record's rows
  std::unique_ptr<dds::StatusWatch> status_watch_;
  std::map<std::string, PeerStatus> peers_;
  std::vector<EventRow> events_;  // the scenario's, as published
  std::map<int, std::string> checkpoints_;
  msg::PlantState state_;
  msg::JointCommand command_;
};

}  // namespace

int run_supervisor_node(const SupervisorOptions& o) {
  RunConfig cfg;
  std::string text;
  std::vector<std::string> weights;
  try {
    text = contract::read_scenario_text(o.scenario_path);
    cfg = parse_scenario(text, o.scenario_path, o.seed);
    weights = controller::read_checkpoints(cfg.controllers, o.scenario_path);
    if (cfg.joint_count() > 31) throw ConfigError(o.scenario_path + ": at most 31 joints");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop-supervisor: %s\n", e.what());
    return 2;
  }
  SupervisorRun run(o, std::move(cfg), std::move(text), std::move(weights));
  return run.run();  // flushes its last status itself
}

}  // namespace armloop::supervisor
