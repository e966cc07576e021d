#include "supervisor/supervisor_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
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
#include "supervisor/peer_table.h"
#include "supervisor/record_stream.h"
#include "supervisor/run_config.h"
#include "supervisor/run_finish.h"
#include "supervisor/step_progress.h"
#include "supervisor/step_recorder.h"
#include "supervisor/supervisor_endpoints.h"

namespace armloop::supervisor {

namespace {

using Clock = std::chrono::steady_clock;

// The recorder drains its readers this often during a run.
constexpr std::chrono::milliseconds kRecordBatch{10};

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
        status_(p_, "supervisor"),
        run_id_(new_run_id()),
        io_(p_, run_id_, n_),
        peers_(n_, run_id_),
        owners_(n_) {
    RecorderSpec spec;
    spec.steps = cfg_.steps;
    spec.joints = n_;
    spec.dt = cfg_.dt();
    spec.loss_after_steps = cfg_.plant.safe_hold.loss_after_steps;
    spec.torque_limits = cfg_.torque_limits();
    spec.run_id = run_id_;
    spec.divergence = cfg_.plant.divergence;
    spec_ = spec;  // the recorder starts with the run (open_record)
  }

  int run() {
    const auto start = Clock::now();
    publish_scenario();
    std::string why;
    if (!wait_ready(why)) return finish_failed(why);
    status_.publish(msg::PARTICIPANT_RUNNING, run_id_);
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
  static std::uint64_t new_run_id() {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
           static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
  }

  void publish_scenario() {
    msg::RunScenario s;
    s.run_id(run_id_);
    s.mode(o_.mode);
    s.source_path(o_.scenario_path);
    s.scenario_text(text_);
    s.seed_override(o_.seed.has_value());
    s.seed(o_.seed.value_or(0));
    s.weights_text(weights_);
    io_.write_scenario(s);
  }

  void publish_event(msg::EventKind kind, std::uint64_t step, double value) {
    io_.write_event(kind, step, value);
  }

  // The scenario's events, each with its effective step, each joint's owner (the ownership
  // handshake: the controller whose READY was accepted), then the start (same writer, reliable,
  // in order: the plant holds every event and every owner before it sees the start).
  void publish_events() {
    for (const EventSpec& e : cfg_.plant.events) {
      publish_event(msg::EVENT_PAYLOAD_MASS, e.step, e.value);
      events_.push_back({e.step, static_cast<double>(e.step) * cfg_.dt(), "payload", e.value, 0});
    }
    for (const JointOwners::Assignment& a : owners_.start()) {
      io_.write_owner(a, 0);
      spdlog::debug("supervisor: joint {} owned by controller instance {} (pid {}), writer {}",
                    a.joint + 1, a.claim.instance, a.claim.pid, guid_text(a.claim.writer));
    }
    // The plant it starts with: a plant process started again later refuses to join.
    publish_event(msg::EVENT_RUN_START, 0, static_cast<double>(peers_.start_run()));
  }

  void poll_status() { io_.poll_status(peers_, owners_); }

  // A restarted controller's claim, accepted once its joint's owner is gone or the joint lost:
  // the joint is handed to it (the plant and the recorder follow the event).
  void hand_over(std::uint64_t step) {
    for (const JointOwners::Assignment& a : owners_.accept_pending()) {
      io_.write_owner(a, step);
      spdlog::warn("supervisor: step {}: joint {} handed to controller instance {} (pid {} on {})",
                   step, a.joint + 1, a.claim.instance, a.claim.pid, a.claim.host);
    }
  }

  std::string peer_problem() const { return peers_.problem(cfg_.plant.tolerates_loss()); }

  bool wait_ready(std::string& why) {
    const bool ok = dds::wait_until(
        [&] {
          poll_status();
          return !peer_problem().empty() || (peers_.all_ready() && owners_.all_claimed());
        },
        [] { return stop_requested(); }, o_.ready_timeout);
    if (stop_requested()) {
      why = "stopped on request before the run started";
      return false;
    }
    why = peer_problem();
    if (ok && why.empty()) return true;
    if (!why.empty()) return false;
    why = "not ready within " + std::to_string(o_.ready_timeout.count() / 1000) +
          " s: " + peers_.not_ready() + " on domain " + std::to_string(o_.domain);
    return false;
  }

  bool drain() { return io_.drain(*recorder_, owners_); }

  std::string run_dir() const { return o_.out_dir.empty() ? "runs/" + cfg_.name : o_.out_dir; }

  // record.pb streamed from the start (docs/faults.md, "Durable records"): the header (with the
  // scenario's text, for `armloop recover`) and the scenario's events now, each step as the
  // recorder hands it on, flushed after every batch. A previous run's files in the directory go:
  // they would pass for this run's. Throws InputError.
  void open_record() {
    const std::string dir = run_dir();
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    for (const char* f :
         {"summary.json", "record.csv", "events.csv", "columns.json", "sensitivity.csv"}) {
      std::filesystem::remove(dir + "/" + f, ec);
    }
    std::vector<std::string> labels;
    for (const auto& c : cfg_.controllers) labels.push_back(c.label());
    RecordInfo info = record_info(cfg_, o_.mode, labels);
    info.scenario_text = text_;
    info.source_path = o_.scenario_path;
    info.seed_override = o_.seed;
    info.run_id = run_id_;
    stream_ = std::make_unique<RecordStreamWriter>(dir + "/record.pb", info);
    for (const EventRow& e : events_) stream_->on_event(e);
    stream_->flush();
    // The window's storage, allocated once.
    recorder_ = std::make_unique<StepRecorder>(spec_, cfg_.reference, *stream_);
  }

  // Receives until the plant is done and every sample is in (or the run failed).
  bool record(std::string& why) {
    try {
      open_record();
    } catch (const InputError& e) {
      why = e.what();
      return false;
    }
    auto last_sample = Clock::now();
    StepProgress progress(cfg_.steps, StepProgress::for_stderr(StepProgress::Output::kLog),
                          "supervisor");
    while (true) {
      // In batches: the recorder is off the loop's critical path, and waking for each of the
      // 1 + n samples of a step took CPU from the plant and the controllers (2 cores, 4
      // processes; docs/performance.md). The readers keep every sample meanwhile.
      std::this_thread::sleep_for(kRecordBatch);
      if (drain()) last_sample = Clock::now();
      poll_status();
      const std::uint64_t recorded = recorder_->advance();
      // Lockstep's flow control toward this recorder, and the end: the plant says DONE once the
      // record is complete (its final statistics in too: the summary's loop figures).
      io_.write_progress(recorder_->finished() && recorder_->run_statistics().has_value());
      hand_over(recorded);
      try {
        stream_->flush();  // what was handed on reaches the kernel: a kill keeps it
      } catch (const InputError& e) {
        why = e.what();
        return false;
      }
      progress.reached(recorded);
      const bool plant_done = peers_.plant_done();
      // Every step and state N; or, when a state was out of bounds, every step before it (the
      // plant stopped there and said DONE: the verdict says diverged).
      if (plant_done && recorder_->finished()) return true;
      if (plant_done && Clock::now() - last_sample > std::chrono::seconds(2)) {
        why = "the plant finished but samples are missing, first at " + recorder_->first_missing();
        return false;
      }
      // A stop first: Ctrl-C reaches every process at once, and the others' STOPPED (or a
      // plant's FAILED) must not read as the reason of a run the user stopped.
      if (stop_requested()) {
        why = "stopped on request at step " + std::to_string(recorded);
        return false;
      }
      why = peer_problem();
      if (!why.empty()) {
        // Let what is already in flight arrive before giving up.
        drain();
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
    // Each controller writes its checkpoint, waits for the store to serve it back, then reports
    // DONE; wait for those briefly, serving the checkpoints meanwhile.
    dds::wait_until(
        [&] {
          io_.take_checkpoints();
          poll_status();
          return peers_.controllers_finished();
        },
        [] { return false; }, std::chrono::seconds(5));
    io_.take_checkpoints();
  }

  RunTiming timing(double wall) const {
    RunTiming t;
    t.wall_time_s = wall;
    t.first_step_s = first_step_s_;
    t.steps_per_second = static_cast<double>(recorder_->recorded()) / wall;
    if (const auto& stats = recorder_->run_statistics(); stats) t.loop = loop_timing(*stats);
    for (int i = 0; i <= n_; ++i) {
      if (const msg::ParticipantStatus* s = peers_.last(i)) {
        t.processes.push_back(
            {PeerTable::name(i), s->host().to_string(), s->pid(), s->startup_s()});
      }
    }
    return t;
  }

  // The rest of the steps and the footer into record.pb; the run directory's other files and
  // the metrics are made from that file, read back row by row (finish_streamed_run).
  int write(double wall, const std::string& failure) {
    const std::string dir = run_dir();
    RunRecord rec;
    RunEnd end;
    std::uint32_t recorded = 0;
    Verdict verdict;
    try {
      if (!recorder_) throw InputError(failure);  // record.pb could not be made
      recorder_->finish(stop_requested());        // a stopped run's record ends where it stopped
      stream_.reset();
      const auto end_of = [&](const RecordFile& file) {
        const RunRecord& r = file.record;
        recorded = static_cast<std::uint32_t>(r.steps_recorded());
        end.failure = failure;
        end.ownership = owners_.problems();
        end.interrupted = stop_requested();
        if (end.failure.empty() && !r.divergence && r.steps_recorded() < cfg_.steps) {
          end.failure = "the record ends at step " + std::to_string(r.steps_recorded()) + " of " +
                        std::to_string(cfg_.steps);
        }
        return end;
      };
      verdict = finish_streamed_run(
          // No figures after a stop: drawing them took seconds, and the launcher killed the
          // supervisor 5 s after Ctrl-C (issue 21). plot_run.py draws them from the directory.
          dir, cfg_, o_.mode, timing(wall), end_of, o_.figures && !stop_requested(),
          [&](const std::string& d) { write_checkpoints(d); }, rec);
    } catch (const InputError& e) {
      spdlog::error("supervisor: {}", e.what());
      status_.publish(msg::PARTICIPANT_FAILED, run_id_, recorded, e.what());
      status_.flush();
      return 1;
    }
    report_faults(cfg_, rec);  // each loss, logged (the verdict lists them)
    const std::string line = verdict.line();
    if (verdict.status != VerdictStatus::kOk) {
      std::fprintf(stderr, "armloop-supervisor: verdict %s\n", line.c_str());
    }
    // The verdict on the status, for `armloop top` and the launcher: DONE when the run reached
    // its end (whatever the verdict), FAILED when it did not. The message field holds 255 bytes.
    const bool reached_end = failure.empty() && !end.interrupted;
    status_.publish(reached_end       ? msg::PARTICIPANT_DONE
                    : end.interrupted ? msg::PARTICIPANT_STOPPED
                                      : msg::PARTICIPANT_FAILED,
                    run_id_, recorded, "verdict " + line.substr(0, 240));
    status_.flush();
    return verdict_exit_code(verdict.status);
  }

  // Each joint's checkpoint received, where the scenario saves one. Throws InputError.
  void write_checkpoints(const std::string& dir) const {
    for (int i = 0; i < n_; ++i) {
      const std::string target =
          controller::weights_target(cfg_.controllers[static_cast<std::size_t>(i)], dir);
      if (target.empty()) continue;
      const auto it = io_.checkpoints().find(i);
      if (it == io_.checkpoints().end()) {
        spdlog::warn("supervisor: joint {}: no checkpoint received, {} not written", i + 1, target);
        continue;
      }
      controller::write_weights_text(target, it->second);
    }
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
  SupervisorEndpoints io_;
  PeerTable peers_;     // the plant's and the controllers' status
  JointOwners owners_;  // who owns each joint (the ownership handshake)
  RecorderSpec spec_;
  std::unique_ptr<RecordStreamWriter> stream_;  // record.pb
  std::unique_ptr<StepRecorder> recorder_;      // samples -> the record's rows -> stream_
  std::vector<EventRow> events_;                // the scenario's, as published
};

}  // namespace

int run_supervisor_node(const SupervisorOptions& o) {
  RunConfig cfg;
  std::string text;
  std::vector<std::string> weights;
  try {
    text = contract::read_scenario_text(o.scenario_path);
    cfg = parse_scenario(text, o.scenario_path, o.seed);
    weights = controller::read_checkpoints(cfg, cfg.controllers);
    if (cfg.joint_count() > 31) throw ConfigError(o.scenario_path + ": at most 31 joints");
    check_run_dir(o.out_dir.empty() ? "runs/" + cfg.name : o.out_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armloop-supervisor: %s\n", e.what());
    return 2;
  }
  SupervisorRun run(o, std::move(cfg), std::move(text), std::move(weights));
  return run.run();  // flushes its last status itself
}

}  // namespace armloop::supervisor
