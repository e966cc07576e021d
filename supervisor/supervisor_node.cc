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
#include "plant_service/command_gate.h"
#include "supervisor/controller_setup.h"
#include "supervisor/fault_report.h"
#include "supervisor/loop_parts.h"
#include "supervisor/metrics.h"
#include "supervisor/run_report.h"
#include "supervisor/run_writer.h"
#include "supervisor/scenario_loader.h"
#include "supervisor/weights_io.h"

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

// What arrived for one step, beside the record's rows: PlantState is 750 bytes for any n (16
// joints' arrays), so the samples go straight into the record's rows (n per step) as they arrive,
// and nothing is kept twice (docs/performance.md: footprint).
struct StepSamples {
  bool has_state = false;
  double payload_mass = 0;                          // PlantState.payload_mass [kg]
  std::uint32_t safe_hold_mask = 0, lost_mask = 0;  // PlantState's, as of state k
  std::uint32_t command_mask = 0;                   // bit j: joint j+1's command arrived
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
    gate_ = plant::CommandGate(n_, run_id_, cfg_.torque_limit, true);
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
    // Every step's samples, allocated once: state 0..N (N carries the last torque). A row
    // starts as "nothing arrived": no diagnostics (NaN, as JointOutput's defaults), no torque.
    steps_.resize(cfg_.steps + 1);
    rows_.assign(cfg_.steps * static_cast<std::size_t>(n_),
                 joint_row(0, 0, 0, 0, 0, controller::kNoValue, controller::JointOutput{}));
    last_command_steps_.resize((cfg_.steps + 1) * static_cast<std::size_t>(n_));
    command_torques_.resize(cfg_.steps * static_cast<std::size_t>(n_));
    guard_events_.assign(static_cast<std::size_t>(n_), {0, 0});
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
    for (const EventSpec& e : cfg_.events) {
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
      if (i > 0 && running_ && cfg_.faults.tolerates_loss()) continue;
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

  // Drains the loop readers into the step arrays; true if anything arrived.
  bool drain() {
    bool any = false;
    while (dds::take_valid(state_reader_, state_)) {
      any = true;
      if (state_.run_id() != run_id_ || state_.step() > cfg_.steps) continue;
      StepSamples& s = steps_[state_.step()];
      s.has_state = true;
      s.payload_mass = state_.payload_mass();
      s.safe_hold_mask = state_.safe_hold_mask();
      s.lost_mask = state_.lost_mask();
      const std::uint64_t k = state_.step();
      for (int j = 0; j < n_; ++j) {
        const auto u = static_cast<std::size_t>(j);
        if (k < cfg_.steps) {
          JointRow& row = rows_[slot(k, j)];
          row.q = state_.q_true()[u];
          row.qdot = state_.qdot_true()[u];
          row.q_meas = state_.q()[u];
          row.qdot_meas = state_.qdot()[u];
        }
        // State k reports the torque the plant applied over step k - 1.
        if (k > 0) rows_[slot(k - 1, j)].u = state_.torque_prev()[u];
        last_command_steps_[slot(k, j)] = state_.last_command_step()[u];
        // As the plant does: a lost joint's next writer may own it.
        if (state_.lost_mask() & (1u << j)) gate_.release(j + 1);
      }
    }
    msg::JointCommand c;
    fdds::SampleInfo info;
    while (command_reader_->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      any = true;
      const int j = c.joint() - 1;
      if (c.step() >= cfg_.steps) continue;
      // The plant's gate, so that the record holds what the plant could apply: the owner's.
      if (gate_.check(c.run_id(), c.joint(), c.step(), c.torque(),
                      dds::writer_id(info.publication_handle),
                      cfg_.steps) != plant::Rejection::kNone) {
        continue;
      }
      command_torques_[slot(c.step(), j)] = c.torque();
      steps_[c.step()].command_mask |= 1u << j;
      // What the controller computed for it (the record's columns).
      const msg::StepDiagnostics& d = c.diagnostics();
      JointRow& row = rows_[slot(c.step(), j)];
      row.q_hat = d.q_hat_next();
      row.e_m = d.model_error();
      row.e_u = d.command_error();
      row.sens_model = d.model_sensitivity();
      row.k1 = d.k1();
      row.k2 = d.k2();
      row.k3 = d.k3();
      row.adapt = d.adaptation_active();
      // The count so far: the newest step's is the run's.
      auto& [guard_step, guard_count] = guard_events_[static_cast<std::size_t>(j)];
      if (c.step() >= guard_step) {
        guard_step = c.step();
        guard_count = d.guard_events();
      }
    }
    msg::LoopStatistics st;
    while (dds::take_valid(stats_reader_, st)) {
      if (st.run_id() == run_id_ && st.participant() == "plant-run") run_stats_ = st;
    }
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

  // Joints whose samples at step k may be missing because the plant held them: a state within
  // the detection window after k reports the joint in safe hold. Sets `known` false when those
  // states have not all arrived yet.
  std::uint32_t held_at(std::uint64_t k, bool& known) const {
    known = true;
    std::uint32_t held = 0;
    const std::uint64_t window = cfg_.faults.safe_hold.loss_after_steps + 2;
    for (std::uint64_t s = k + 1; s <= std::min<std::uint64_t>(k + window, cfg_.steps); ++s) {
      if (!steps_[s].has_state) {
        known = false;
        continue;
      }
      held |= steps_[s].safe_hold_mask;
    }
    return held;
  }

  // "step k: state, command of joint 2, ..." for the first incomplete step.
  std::string first_missing() const {
    for (std::uint64_t k = 0; k < cfg_.steps; ++k) {
      const StepSamples& s = steps_[k];
      std::string what;
      if (!s.has_state) what = "state";
      for (int j = 0; j < n_; ++j) {
        if (!(s.command_mask & (1u << j)))
          what +=
              (what.empty() ? "" : ", ") + std::string("command of joint ") + std::to_string(j + 1);
      }
      if (!what.empty()) return "step " + std::to_string(k) + ": " + what;
    }
    return steps_[cfg_.steps].has_state ? "none" : "the final state";
  }

  // Advances recorded_ over the steps that are complete, up to k. A joint the plant held is
  // excused from commands (the record marks the gap with fault events).
  bool complete_up_to(std::uint64_t k) {
    for (; recorded_ < k; ++recorded_) {
      if (!step_complete(recorded_)) return false;
    }
    return true;
  }

  bool step_complete(std::uint64_t k) const {
    const std::uint32_t all = (1u << n_) - 1u;
    const StepSamples& s = steps_[k];
    if (!s.has_state) return false;
    if (s.command_mask == all) return true;
    bool known = false;
    const std::uint32_t held = held_at(k, known);
    return (s.command_mask | held) == all;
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
      complete_up_to(cfg_.steps);
      while (next_progress > 0 && recorded_ >= next_progress && next_progress <= cfg_.steps) {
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
      if (plant_done && recorded_ >= cfg_.steps && steps_[cfg_.steps].has_state) return true;
      if (plant_done && Clock::now() - last_sample > std::chrono::seconds(2)) {
        why = "the plant finished but samples are missing, first at " + first_missing();
        return false;
      }
      why = peer_problem();
      if (!why.empty()) {
        // Let what is already in flight arrive before giving up.
        drain();
        return false;
      }
      if (stop_requested()) {
        why = "stopped at step " + std::to_string(recorded_);
        return false;
      }
      if (Clock::now() - last_sample > o_.stall_timeout) {
        why = "no sample for " + std::to_string(o_.stall_timeout.count() / 1000) + " s at step " +
              std::to_string(recorded_);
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

  // The record from the rows (moved out: the samples are gone afterwards): the reference, the
  // commanded torque where no later state reports the applied one, the fault events; steps
  // without a state are left out.
  RunRecord take_record() {
    RunRecord rec;
    rec.joint_count = n_;
    rec.steps_expected = cfg_.steps;
    rec.steps.reserve(cfg_.steps);
    for (const auto& c : cfg_.controllers) rec.controller.push_back(c.label());
    rec.events = events_;
    for (const auto& [step, count] : guard_events_) rec.guard_events.push_back(count);
    if (run_stats_) {
      const msg::LoopStatistics& s = *run_stats_;
      rec.rejected = {{"wrong_run", s.rejected_wrong_run()},
                      {"joint", s.rejected_joint()},
                      {"non_finite", s.rejected_non_finite()},
                      {"over_limit", s.rejected_over_limit()},
                      {"stale", s.rejected_stale()},
                      {"future", s.rejected_future()},
                      {"foreign_writer", s.rejected_foreign_writer()}};
    }
    controller::ArmSignals arm;
    JointVector q_d_next;
    add_fault_events(rec);
    std::size_t kept = 0;  // rows of steps with a state, compacted in place
    for (std::uint64_t k = 0; k < cfg_.steps; ++k) {
      const StepSamples& s = steps_[k];
      if (!step_complete(k)) ++rec.samples_lost;
      if (!s.has_state) continue;  // nothing to show for this step
      sample_reference(cfg_, k, arm, q_d_next);
      rec.steps.push_back({k, static_cast<double>(k) * cfg_.dt(), s.payload_mass});
      for (int i = 0; i < n_; ++i) {
        JointRow& row = rows_[slot(k, i)];
        row.q_d = arm.q_d[i];
        // No state k + 1 to report the applied torque: the command, limited as the plant would.
        if (!steps_[k + 1].has_state && (s.command_mask & (1u << i))) {
          row.u = applied_torque(cfg_, command_torques_[slot(k, i)]);
        }
        if (kept != slot(k, i)) rows_[kept] = row;
        ++kept;
      }
    }
    rows_.resize(kept);
    rec.joints = std::move(rows_);
    return rec;
  }

  // The plant's safe-hold transitions as record events (state k + 1 reports the torque of step k),
  // after the scenario's events, ordered by step.
  void add_fault_events(RunRecord& rec) const {
    std::uint32_t hold = 0, lost = 0;
    for (std::uint64_t k = 1; k <= cfg_.steps; ++k) {
      if (!steps_[k].has_state) continue;
      const StepSamples& st = steps_[k];
      for (int j = 0; j < n_; ++j) {
        const std::uint32_t bit = 1u << j;
        const bool was_lost = lost & bit, was_held = hold & bit;
        const bool is_lost = st.lost_mask & bit, is_held = st.safe_hold_mask & bit;
        const double t = static_cast<double>(k - 1) * cfg_.dt();
        if (is_lost && !was_lost) {
          rec.events.push_back({k - 1, t, kJointLostEvent,
                                static_cast<double>(last_command_steps_[slot(k, j)]), j + 1});
        } else if (is_held && !is_lost && (was_lost || !was_held)) {
          rec.events.push_back({k - 1, t, kHandoverEvent, 0.0, j + 1});
        } else if (!is_held && was_held) {
          rec.events.push_back({k - 1, t, kJointLiveEvent, 0.0, j + 1});
        }
      }
      hold = st.safe_hold_mask;
      lost = st.lost_mask;
    }
    std::stable_sort(rec.events.begin(), rec.events.end(),
                     [](const EventRow& a, const EventRow& b) { return a.step < b.step; });
  }

  RunTiming timing(double wall) const {
    RunTiming t;
    t.wall_time_s = wall;
    t.first_step_s = first_step_s_;
    t.steps_per_second = static_cast<double>(cfg_.steps) / wall;
    if (run_stats_) {
      LoopTiming l;
      l.latency_p50_us = run_stats_->latency_p50_us();
      l.latency_p99_us = run_stats_->latency_p99_us();
      l.latency_p999_us = run_stats_->latency_p999_us();
      l.latency_max_us = run_stats_->latency_max_us();
      l.jitter_p50_us = run_stats_->jitter_p50_us();
      l.jitter_p99_us = run_stats_->jitter_p99_us();
      l.jitter_p999_us = run_stats_->jitter_p999_us();
      l.jitter_max_us = run_stats_->jitter_max_us();
      l.period_mean_us = run_stats_->period_mean_us();
      l.period_stddev_us = run_stats_->period_stddev_us();
      l.period_max_us = run_stats_->period_max_us();
      l.missed_deadlines = run_stats_->missed_deadlines();
      l.soft_timeouts = run_stats_->soft_timeouts();
      l.max_command_age_steps = run_stats_->max_command_age();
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
    const RunRecord rec = take_record();
    release_samples();  // the record has what it needs: the run directory's writers need room
    const RunMetrics metrics = compute_metrics(cfg_, rec);
    const RunTiming t = timing(wall);
    try {
      write_run(dir, cfg_, o_.mode, rec, metrics, t);
      for (int i = 0; i < n_; ++i) {
        const std::string target = weights_target(cfg_, i, dir);
        if (target.empty()) continue;
        const auto it = checkpoints_.find(i);
        if (it == checkpoints_.end()) {
          spdlog::warn("supervisor: joint {}: no checkpoint received, {} not written", i + 1,
                       target);
          continue;
        }
        write_weights_text(target, it->second);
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
      status_.publish(msg::PARTICIPANT_FAILED, run_id_, static_cast<std::uint32_t>(recorded_), why);
      status_.flush();
      return 1;
    }
    status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(cfg_.steps));
    status_.flush();
    return 0;
  }

  // Index of joint j (0-based) at step k in the step-major per-joint arrays.
  std::size_t slot(std::uint64_t k, int j) const {
    return static_cast<std::size_t>(k) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j);
  }

  void release_samples() {
    std::vector<StepSamples>().swap(steps_);
    std::vector<JointRow>().swap(rows_);
    std::vector<std::uint32_t>().swap(last_command_steps_);
    std::vector<double>().swap(command_torques_);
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
  plant::CommandGate gate_{n_, 0, cfg_.torque_limit, true};  // run id set in the constructor
  std::unique_ptr<dds::StatusWatch> status_watch_;
  std::map<std::string, PeerStatus> peers_;
  std::vector<StepSamples> steps_;                 // 0..N
  std::vector<JointRow> rows_;                     // N x n, step-major: the record's rows
  std::vector<std::uint32_t> last_command_steps_;  // (N + 1) x n: PlantState.last_command_step
  std::vector<double> command_torques_;            // N x n: the commanded torque [N*m]
  // Per joint: the step of the newest diagnostics taken, and its guard-event count.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> guard_events_;
  std::vector<EventRow> events_;
  std::map<int, std::string> checkpoints_;
  std::optional<msg::LoopStatistics> run_stats_;
  msg::PlantState state_;
  std::uint64_t recorded_ = 0;  // steps 0..recorded_-1 are complete
};

}  // namespace

int run_supervisor_node(const SupervisorOptions& o) {
  RunConfig cfg;
  std::string text;
  std::vector<std::string> weights;
  try {
    text = read_scenario_text(o.scenario_path);
    cfg = parse_scenario(text, o.scenario_path, o.seed);
    weights = read_checkpoints(cfg, o.scenario_path);
    if (cfg.joint_count() > 31) throw ConfigError(o.scenario_path + ": at most 31 joints");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop-supervisor: %s\n", e.what());
    return 2;
  }
  SupervisorRun run(o, std::move(cfg), std::move(text), std::move(weights));
  return run.run();  // flushes its last status itself
}

}  // namespace armloop::supervisor
