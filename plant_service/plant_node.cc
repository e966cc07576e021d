#include "plant_service/plant_node.h"

#include <fastdds/rtps/common/Time_t.h>
#include <spdlog/spdlog.h>

#include <time.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "common/cli.h"
#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/errors.h"
#include "common/loop_listener.h"
#include "common/matched_readers.h"
#include "common/stop_signal.h"
#include "plant_service/freerun_clock.h"
#include "plant_service/plant_config.h"
#include "plant_service/plant_endpoints.h"
#include "plant_service/plant_loop.h"
#include "run_contract/scenario_channel.h"

namespace armloop::plant {

namespace {

using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;
namespace fdds = eprosima::fastdds::dds;

// Steps between looks at the others' status (watch_peers) when all is well.
constexpr std::uint64_t kPeerWatchSteps = 64;
// The loops' result when a state out of the divergence bounds stopped the run (not an exit code).
constexpr int kDivergedRun = -3;

std::int64_t wall_now_ns() {
  eprosima::fastrtps::rtps::Time_t t;
  eprosima::fastrtps::rtps::Time_t::now(t);
  return t.to_ns();
}

std::string joints_of(std::uint32_t mask) {
  std::string out;
  for (int i = 0; i < 32; ++i) {
    if (mask & (1u << i)) out += (out.empty() ? "" : ", ") + std::to_string(i + 1);
  }
  return out;
}

// Says which joints changed mode at step k (SafeHold::apply's mask): lost, handed over, live.
void log_mode_changes(const SafeHold& hold, std::uint32_t changed, std::uint64_t k,
                      const SafeHoldParams& params) {
  for (int i = 0; changed != 0 && i < kMaxJoints; ++i) {
    if (!(changed & (1u << i))) continue;
    switch (hold.mode(i)) {
      case JointMode::kLost:
        spdlog::warn("plant: joint {} lost at step {} (newest command for step {}): {} applied",
                     i + 1, k, hold.last_command_step(i), fallback_name(params.fallback));
        break;
      case JointMode::kHandover:
        spdlog::warn("plant: joint {}: controller back at step {}, ramping over {} steps", i + 1, k,
                     params.ramp_steps);
        break;
      case JointMode::kLive:
        spdlog::info("plant: joint {}: controller in charge again from step {}", i + 1, k);
        break;
    }
  }
}

// One run of the plant, from the received scenario to the last step: the DDS side of PlantLoop
// (plant_loop.h, pure), over the plant's endpoints (plant_endpoints.h). It offers the steps'
// parts; LockstepDriver (below) sequences them in lockstep, loop_freerun on the wall clock (its
// period on the main thread, the commands taken there at the end of each period).
class LockstepDriver;

class PlantRun {
 public:
  PlantRun(dds::Participant& p, dds::MatchedReaders& matched, dds::LoopListener& listener,
           dds::StatusPublisher& status, const contract::ReceivedScenario& rs,
           const PlantConfig& own, const PlantNodeOptions& options)
      : listener_(listener),
        status_(status),
        received_(rs),
        cfg_(rs.basics),
        own_(own),
        run_id_(rs.sample.run_id()),
        freerun_(rs.freerun()),
        options_(options),
        n_(cfg_.joint_count()),
        io_(p, matched, n_, freerun_ ? period() : std::chrono::microseconds(0)),
        loop_(cfg_, own_, run_id_, freerun_,
              lockstep_clock(n_, options.soft_timeout, options.hard_timeout, own_)) {
    std::random_device rd;
    state_.plant_run_id((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
  }

  // The run, from the controllers' match to the last state and the whole-run statistics.
  int run();

 private:
  friend class LockstepDriver;  // sequences the steps below in lockstep

  std::chrono::microseconds period() const {
    return std::chrono::microseconds(static_cast<std::int64_t>(std::llround(cfg_.dt() * 1e6)));
  }

  int fail(const std::string& message) {
    spdlog::error("plant: {}", message);
    status_.publish(msg::PARTICIPANT_FAILED, run_id_, static_cast<std::uint32_t>(k_), message);
    return 1;
  }

  // Stopped on request (SIGINT, SIGTERM: someone's Ctrl-C): said as a stop, not a failure
  // (issue 21: "[error] plant: stopped", and the verdict "plant failed: stopped").
  int stopped(const std::string& message) {
    spdlog::info("plant: {} (stop requested)", message);
    status_.publish(msg::PARTICIPANT_STOPPED, run_id_, static_cast<std::uint32_t>(k_), message);
    return cli::kExitInterrupted;
  }

  // Takes new events; returns true once the run-start event has been seen. Only the supervisor's
  // (the participant that published the scenario): in the open profile anyone may write events,
  // and an owner event from anyone else would hand a joint to a stranger.
  bool drain_events() {
    msg::ScenarioEvent& e = event_;
    fdds::SampleInfo info;
    while (io_.event_reader()->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || e.run_id() != run_id_) continue;
      if (!received_.from_supervisor(dds::writer_guid(info.publication_handle))) {
        if (foreign_events_++ == 0) {
          spdlog::warn("plant: events from writer {}, not the supervisor's participant: ignored",
                       guid_text(dds::writer_guid(info.publication_handle)));
        }
        continue;
      }
      if (e.kind() == msg::EVENT_RUN_START) {
        started_ = true;
        // Started with another plant process: this one was started again mid-run.
        if (e.value() != static_cast<double>(status_.instance())) joined_late_ = true;
      }
      if (e.kind() == msg::EVENT_PAYLOAD_MASS) {
        loop_.schedule_payload(e.event_id(), e.effective_step(), e.value());
      }
      if (e.kind() == msg::EVENT_JOINT_OWNER) take_owner(e);
    }
    return started_;
  }

  // The supervisor's decision in the ownership handshake (docs/faults.md, "Ownership"): joint
  // e.joint() takes commands from e.writer() only, from now on. A lost joint handed to a
  // restarted controller is waited for again in lockstep (the barrier's rejoin).
  void take_owner(const msg::ScenarioEvent& e) {
    const int j = e.joint() - 1;
    if (j < 0 || j >= n_) {
      spdlog::warn("plant: owner event {} names joint {} of {}: ignored", e.event_id(), e.joint(),
                   n_);
      return;
    }
    owners_assigned_ |= 1u << j;
    const bool lost = loop_.assign_owner(j, e.writer());
    if (started_) {
      spdlog::warn("plant: step {}: joint {} handed to writer {} (controller instance {:.0f})", k_,
                   j + 1, guid_text(e.writer()), e.value());
    }
    if (lost && !freerun_) loop_.barrier().rejoin(j);
  }

  // The supervisor's events, and those due at step k_ applied.
  void apply_due_events() {
    drain_events();
    loop_.apply_events(k_, [&](const PlantLoop::EventNote& e) {
      if (e.late) {
        spdlog::warn("plant: event {} for step {} arrived late, applied at step {}", e.event_id,
                     e.due_step, k_);
      }
      if (e.refused)
        spdlog::warn("plant: event {}: payload {} kg rejected", e.event_id, e.payload_kg);
    });
  }

  // State k_ out: each joint's JointState first (the loop's critical path), then the
  // recorder's PlantState.
  void send_states() {
    loop_.measure();
    published_ns_ = wall_now_ns();
    send_joint_states(loop_.barrier().all_joints());
    publish_state(k_);
  }

  void send_joint_states(std::uint32_t mask) {
    for (int i = 0; i < n_; ++i) {
      if (!(mask & (1u << i))) continue;
      loop_.fill_joint_state(i, k_, joint_);
      io_.write_joint_state(i, joint_);
    }
  }

  void publish_state(std::uint64_t k) {
    loop_.fill_state(k, state_);
    if (!io_.write_state(state_) && !recorder_drop_warned_) {
      // DDS refused it (the writers keep last, so not for a slow reader): this step's record
      // is lost (the supervisor names the step). Said once; rare by construction.
      recorder_drop_warned_ = true;
      spdlog::warn("plant: step {}: PlantState not sent (DDS refused the write)", k);
    }
  }

  void publish_statistics(bool whole_run) {
    msg::LoopStatistics s = loop_.statistics(whole_run);
    io_.write_statistics(s);
  }

  // Every command received on joint `channel`'s partition (1-based) through the loop's gate.
  void take_commands_of(int channel) {
    fdds::SampleInfo info;
    fdds::DataReader* reader = io_.command_readers()[static_cast<std::size_t>(channel - 1)];
    while (reader->take_next_sample(&command_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      loop_.offer(command_, dds::writer_id(info.publication_handle), k_, channel,
                  static_cast<double>(info.reception_timestamp.to_ns() - published_ns_) * 1e-3);
    }
  }

  // Safe hold and the RK4 step (plant_loop.h), logged when a joint changes mode.
  void advance() { log_mode_changes(loop_.hold(), loop_.advance(k_), k_, own_.safe_hold); }

  // Status of the others: the supervisor gone or failed ends the run (nothing would record it).
  // (A restarted controller rejoins through the ownership handshake: take_owner.) Returns why
  // the run must end, or "".
  std::string watch_peers() {
    // The recorder's PlantState reader gone (unmatched: its participant's lease ran out) is the
    // supervisor gone as well, whichever of the two Fast DDS reports first.
    if (io_.state_readers_matched() < cfg_.plant_state_readers) {
      return "the supervisor vanished at step " + std::to_string(k_) +
             " (its state reader is gone): run ended (a real drive would brake here)";
    }
    while (io_.status_watch().next(peer_, gone_)) {
      if (!gone_.empty()) {
        if (gone_.name == "supervisor") {
          return "the supervisor vanished at step " + std::to_string(k_) +
                 ": run ended (a real drive would brake here)";
        }
        continue;
      }
      if (peer_.run_id() != run_id_) continue;
      const std::string who = peer_.participant().to_string();
      if (who == "supervisor" && peer_.state() == msg::PARTICIPANT_FAILED) {
        return "the supervisor failed: " + peer_.message().to_string();
      }
    }
    return "";
  }

  int loop_freerun() {
    FreeRunClock clock(std::chrono::duration_cast<std::chrono::nanoseconds>(period()));
    timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    clock.start(now);
    for (k_ = 0; k_ < cfg_.steps; ++k_) {
      if (stop_requested()) return stopped("stopped at step " + std::to_string(k_));
      apply_due_events();
      if ((k_ % kPeerWatchSteps) == 0) {  // the others' status (128 ms at 500 Hz)
        if (const std::string why = watch_peers(); !why.empty()) return fail(why);
      }
      send_states();
      // Sleep to the end of the period (absolute: no drift), then apply the newest commands.
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &clock.next_deadline(), nullptr);
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (clock.missed(now)) loop_.stats().add_missed_deadline();
      loop_.stats().add_step(Clock::now());  // the period between wake-ups, as the OS floor's
      for (int channel = 1; channel <= n_; ++channel) take_commands_of(channel);
      advance();
      if (loop_.stats().window_due()) publish_statistics(false);
      if (k_ + 1 < cfg_.steps && (divergence_ = loop_.divergence(k_ + 1))) {
        ++k_;
        return kDivergedRun;
      }
    }
    return 0;
  }

  // Lockstep's flow control toward the recorder (RecorderProgress, docs/interfaces.md): state k
  // must wait while k is more than kRecorderWindowSteps ahead of the newest state the recorder
  // took, so that it never falls behind the writers' keep-last histories. Takes the newest
  // progress from the supervisor's participant only when near the window (not every step).
  bool recorder_behind(std::uint64_t k) {
    if (recorder_unheld_ || k <= recorder_step_ + dds::kRecorderWindowSteps) return false;
    take_progress();
    return k > recorder_step_ + dds::kRecorderWindowSteps;
  }

  void take_progress() {
    msg::RecorderProgress p;
    fdds::SampleInfo info;
    while (io_.progress_reader()->take_next_sample(&p, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || p.run_id() != run_id_) continue;
      if (!received_.from_supervisor(dds::writer_guid(info.publication_handle))) continue;
      recorder_step_ = std::max<std::uint64_t>(recorder_step_, p.step());
      recorder_complete_ = recorder_complete_ || p.complete();
    }
  }

  // The end of the run (state N, or the diverged state, and the final statistics are out): DONE
  // only once the recorder says its record is complete, or after 2 s (a recorder that is gone).
  // The recorder's word, not an acknowledgement from every matched reader: a reader that never
  // acknowledged held the end 2 s per writer, and lockstep's steps/s with it (issue 18).
  void wait_for_recorder() {
    dds::wait_until(
        [&] {
          take_progress();
          return recorder_complete_;
        },
        [] { return stop_requested(); }, std::chrono::seconds(2));
  }

  // The joints whose state writer is not matched with a reader of its owner's participant, once
  // that has been waited for (bounded): state 0 must reach the owner, and a volatile reader gets
  // only what is written after the writer matched it. A count of matches (the first ready wait) is
  // met by any reader of the partition, an outside one that joined first too (matched_readers.h).
  std::uint32_t owners_unmatched() {
    const auto unmatched = [&] {
      std::uint32_t mask = 0;
      for (int i = 0; i < n_; ++i) {
        if (!io_.joint_writer_matched_with(i, loop_.owner(i))) mask |= 1u << i;
      }
      return mask;
    };
    dds::wait_until([&] { return unmatched() == 0; }, [] { return stop_requested(); },
                    options_.ready_timeout);
    return unmatched();
  }

  // Lockstep: state k_ (just reached) out of bounds. Kept for the end of the run.
  bool diverged() {
    divergence_ = loop_.divergence(k_);
    return divergence_.has_value();
  }

  // The end of a diverged run: state k_ (the one out of bounds) out, so that the recorder has it,
  // then DONE at that step: the controllers end, the supervisor's verdict says diverged.
  int end_diverged() {
    const std::string why = "diverged: " + divergence_->describe(own_.divergence) + ": run stopped";
    spdlog::error("plant: {}", why);
    publish_state(k_);
    publish_statistics(true);
    wait_for_recorder();
    status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(k_), why);
    return 0;
  }

  dds::LoopListener& listener_;
  dds::StatusPublisher& status_;
  const contract::ReceivedScenario& received_;
  const contract::RunBasics& cfg_;
  const PlantConfig& own_;  // the plant's part of the run
  std::uint64_t run_id_;
  bool freerun_;
  PlantNodeOptions options_;
  int n_;
  PlantEndpoints io_;
  PlantLoop loop_;
  bool recorder_drop_warned_ = false;
  msg::ParticipantStatus peer_;
  dds::StatusWatch::Gone gone_;
  bool started_ = false;
  bool joined_late_ = false;
  std::uint32_t owners_assigned_ = 0;  // bit j: joint j + 1 has an owner (the handshake)
  std::uint64_t foreign_events_ = 0;   // events from another participant than the supervisor's
  std::uint64_t recorder_step_ = 0;    // the newest state the recorder reported taken
  bool recorder_unheld_ = false;       // the recorder stalled: no more waiting for it
  bool recorder_complete_ = false;     // the recorder said its record is complete
  msg::ScenarioEvent event_;
  std::uint64_t k_ = 0;
  std::int64_t published_ns_ = 0;
  std::optional<Divergence> divergence_;  // the state that stopped the run
  msg::PlantState state_;
  msg::JointState joint_;
  msg::JointCommand command_;
};

// Lockstep over the command readers' DataReader listener (common/loop_listener.h): the receive
// thread that takes the last command of step k advances the arm and publishes state k + 1, so no
// thread is woken in between. The main thread keeps the clock, under the listener's lock: the
// soft and loss timeouts, a rejoining controller's resends, the stop signal (the barrier decides,
// lockstep_barrier.h); it never takes from a listened reader (Fast DDS calls the listener with
// that reader's lock held).
class LockstepDriver : public dds::LoopListener::Target {
 public:
  LockstepDriver(PlantRun& run, dds::LoopListener& listener) : run_(run), listener_(listener) {}

  // Lockstep: the main thread starts step 0 and then keeps the clock; the listener (on_samples)
  // and the loss timeout complete the steps (progress).
  int run() {
    run_.k_ = 0;
    const dds::ListeningScope scope(listener_, *this, run_.io_.command_readers());
    auto lock = listener_.lock();
    if (begin_step()) progress();
    while (!finished_) {
      // Wakes at the end of the run, else when the clock of the step under way may have
      // something to say (a step that started later only moves that moment later); every
      // millisecond while the recorder holds the next step.
      listener_.wait_for(lock, held_ ? std::chrono::milliseconds(1)
                                     : run_.loop_.barrier().next_check(Clock::now()));
      if (finished_) break;
      if (stop_requested()) {
        end_run(
            run_.stopped("stopped at step " + std::to_string(run_.k_)));  // no callback steps on
        break;
      }
      if (held_) {
        release_if_recorded(Clock::now());
        continue;
      }
      check_step_clock(Clock::now());
    }
    return result_;
  }

  // The listener's call (its lock held): one joint's new commands; maybe the step is complete.
  void on_samples(fdds::DataReader* reader) override {
    if (finished_) return;  // (held_: the commands are taken, the step waits for the recorder)
    const auto& readers = run_.io_.command_readers();
    const auto it = std::find(readers.begin(), readers.end(), reader);
    if (it != readers.end()) run_.take_commands_of(static_cast<int>(it - readers.begin()) + 1);
    progress();
  }

 private:
  // Starts step k: events due, the others' status, state k out, what the barrier waits for.
  // False if the run must end (result_ says how).
  bool begin_step() {
    const Clock::time_point start = Clock::now();
    run_.apply_due_events();
    // The others' status: each call asks Fast DDS for the state writer's matches (a lock), so
    // every 64 steps, and at every step while a joint is lost (its controller's return).
    if ((run_.k_ % kPeerWatchSteps) == 0 || run_.loop_.hold().lost_mask() != 0) {
      if (const std::string why = run_.watch_peers(); !why.empty()) {
        end_run(run_.fail(why));
        return false;
      }
    }
    run_.send_states();
    // Wait for every joint that is live, or lost with its controller back (rejoining).
    run_.loop_.barrier().begin_step(run_.k_, run_.loop_.hold().lost_mask(), start);
    return true;
  }

  // Completes every step whose expected commands are in (several if every joint is lost).
  void progress() {
    while (!finished_ && !held_ && run_.loop_.barrier().complete()) {
      run_.loop_.barrier().finish_step();
      run_.advance();
      run_.loop_.stats().add_step(Clock::now());
      if (run_.loop_.stats().window_due()) run_.publish_statistics(false);
      if (++run_.k_ == run_.cfg_.steps) {
        end_run(0);
        return;
      }
      if (run_.diverged()) {
        end_run(kDivergedRun);
        return;
      }
      if (run_.recorder_behind(run_.k_)) {  // state k waits for the recorder (main thread)
        held_ = true;
        held_since_ = Clock::now();
        return;
      }
      if (!begin_step()) return;
    }
  }

  // The main thread's look while the recorder holds step k: go on once it has caught up, or once
  // it has not moved for the hard timeout (it is stuck, not slow: its record will say what it
  // missed, and the run is not the recorder's to stop).
  void release_if_recorded(Clock::time_point now) {
    if (run_.recorder_behind(run_.k_)) {
      if (now - held_since_ < run_.options_.hard_timeout) return;
      spdlog::warn(
          "plant: step {}: the recorder is at step {} and did not move for {} ms: "
          "stepping on without waiting for it",
          run_.k_, run_.recorder_step_, run_.options_.hard_timeout.count());
      run_.recorder_unheld_ = true;
    }
    held_ = false;
    if (begin_step()) progress();
  }

  void end_run(int result) {
    result_ = result;
    finished_ = true;
    listener_.notify();
  }

  // The main thread's look at the clock of step run_.k_ (the lock held): what the barrier decided,
  // carried out: the end of the run, the loss of a joint that does not answer in time, a
  // rejoining controller's resend, the soft warning.
  void check_step_clock(Clock::time_point now) {
    const BarrierActions a = run_.loop_.barrier().check_clock(now);
    if (a.loss_timeout) {
      if (a.end_run) {
        end_run(run_.fail("no command from joint " + joints_of(a.missing) + " for step " +
                          std::to_string(run_.k_) + " within " +
                          std::to_string(run_.loop_.barrier().params().loss_timeout.count()) +
                          " ms (faults.on_loss: end)"));
        return;
      }
      for (int i = 0; i < run_.n_; ++i) {
        if (a.late_rejoiners & (1u << i)) {
          spdlog::warn("plant: joint {}: its restarted controller did not answer step {}", i + 1,
                       run_.k_);
        }
        if (a.lose & (1u << i)) run_.loop_.hold().lose(i, run_.k_);
      }
      progress();  // the step goes on without them
      return;
    }
    if (a.resend != 0) run_.send_joint_states(a.resend);
    if (a.soft_timeout) {
      run_.loop_.stats().add_soft_timeout();
      spdlog::warn("plant: step {}: waiting for commands longer than {} ms", run_.k_,
                   run_.options_.soft_timeout.count());
    }
  }

 private:
  PlantRun& run_;
  dds::LoopListener& listener_;
  bool finished_ = false;  // the run ended (result_: 0, or fail's); under the listener's lock
  int result_ = 0;
  bool held_ = false;  // step k_ waits for the recorder (RecorderProgress), since held_since_
  Clock::time_point held_since_;
};

int PlantRun::run() {
  // Ready: every controller's command writer and state reader, and the supervisor, matched. The
  // supervisor by name (its participant sent the scenario); the controllers are named once the
  // supervisor has said who owns each joint (owners_unmatched).
  const bool matched = dds::wait_until(
      [&] {
        return io_.command_writers_matched() == n_ && io_.joint_readers_matched() == n_ &&
               io_.state_readers_matched() >= cfg_.plant_state_readers &&
               io_.state_writer_matched_with(received_.writer);
      },
      [] { return stop_requested(); }, options_.ready_timeout);
  if (!matched && stop_requested()) return stopped("stopped before the run started");
  if (!matched) {
    return fail("not every controller matched within " +
                std::to_string(options_.ready_timeout.count() / 1000) +
                " s: " + io_.matches(cfg_.plant_state_readers));
  }
  status_.publish(msg::PARTICIPANT_READY, run_id_);
  spdlog::info("plant: ready ({} joints, {} steps, {})", n_, cfg_.steps,
               freerun_ ? "freerun" : "lockstep");
  if (!dds::wait_until([&] { return drain_events(); }, [] { return stop_requested(); },
                       options_.ready_timeout)) {
    if (stop_requested()) return stopped("stopped before the run started");
    return fail("no run start from the supervisor");
  }
  if (joined_late_) {
    // Reported under run id 0: the run's plant is another process, and this status (same
    // participant name) must not read as that plant failing.
    const std::string why = "run " + std::to_string(run_id_) +
                            " is under way with another plant process: a plant cannot join a "
                            "run mid-way (the arm's state went with the old one); start a new run";
    spdlog::error("plant: {}", why);
    status_.publish(msg::PARTICIPANT_FAILED, 0, 0, why);
    return 1;
  }
  if (const std::uint32_t all = (1u << n_) - 1; (owners_assigned_ & all) != all) {
    return fail("the run started without an owner for joint " + joints_of(all & ~owners_assigned_) +
                " (the supervisor names each joint's command writer before the start)");
  }
  if (const std::uint32_t unmatched = owners_unmatched(); unmatched != 0) {
    if (stop_requested()) return stopped("stopped before the run started");
    return fail("joint " + joints_of(unmatched) + ": the state writer did not match its owner's " +
                "reader within " + std::to_string(options_.ready_timeout.count() / 1000) +
                " s (the owner's participant is not this plant's peer on its partition)");
  }
  status_.publish(msg::PARTICIPANT_RUNNING, run_id_);
  const int rc = freerun_ ? loop_freerun() : LockstepDriver(*this, listener_).run();
  if (rc == kDivergedRun) return end_diverged();
  if (rc != 0) return rc;
  publish_state(cfg_.steps);  // state N carries the torque of the last step
  publish_statistics(true);
  wait_for_recorder();
  status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(cfg_.steps));
  spdlog::info("plant: done, {} steps", cfg_.steps);
  return 0;
}

}  // namespace

int run_plant_node(const PlantNodeOptions& options) {
  dds::LoopListener listener;   // outlives the participant's readers (loop_listener.h)
  dds::MatchedReaders matched;  // and its writers (matched_readers.h)
  dds::Participant participant(options.domain, options.profile, "armloop-plant");
  dds::StatusPublisher status(participant, "plant");
  std::optional<contract::ReceivedScenario> received;
  PlantConfig own;
  try {
    received = contract::wait_for_scenario(participant, options.scenario_timeout);
    own = resolve_plant_config(received->source, received->basics);
  } catch (const ConfigError& e) {
    spdlog::error("plant: {}", e.what());
    status.publish(msg::PARTICIPANT_FAILED, 0, 0, e.what());
    status.flush();
    return 2;
  } catch (const std::runtime_error& e) {
    spdlog::error("plant: {}", e.what());
    status.publish(msg::PARTICIPANT_FAILED, 0, 0, e.what());
    status.flush();
    return 1;
  }
  spdlog::info("plant: scenario '{}' (run {:016x})", received->basics.name,
               received->sample.run_id());
  int rc = 1;
  try {
    PlantRun run(participant, matched, listener, status, *received, own, options);
    rc = run.run();
  } catch (const std::exception& e) {  // DDS refusing an entity, a parameter out of range
    spdlog::error("plant: {}", e.what());
    status.publish(msg::PARTICIPANT_FAILED, received->sample.run_id(), 0, e.what());
    rc = dynamic_cast<const ConfigError*>(&e) != nullptr ? 2 : 1;
  }
  status.flush(dds::exit_flush_timeout(rc));
  return rc;
}

}  // namespace armloop::plant
