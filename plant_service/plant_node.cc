#include "plant_service/plant_node.h"

#include <fastdds/rtps/common/Time_t.h>
#include <spdlog/spdlog.h>

#include <time.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/errors.h"
#include "common/loop_listener.h"
#include "common/stop_signal.h"
#include "plant_service/command_gate.h"
#include "plant_service/lockstep_barrier.h"
#include "plant_service/loop_statistics.h"
#include "plant_service/plant.h"
#include "plant_service/plant_config.h"
#include "plant_service/safe_hold.h"
#include "plant_service/sensor.h"
#include "run_contract/scenario_channel.h"

namespace armloop::plant {

namespace {

using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;
namespace fdds = eprosima::fastdds::dds;
using dds::publication_matches;
using dds::subscription_matches;
using dds::to_duration;

// Steps between looks at the others' status (watch_peers) when all is well.
constexpr std::uint64_t kPeerWatchSteps = 64;

std::int64_t wall_now_ns() {
  eprosima::fastrtps::rtps::Time_t t;
  eprosima::fastrtps::rtps::Time_t::now(t);
  return t.to_ns();
}

// One run of the plant, from the received scenario to the last step.
//
// Lockstep steps inside the command readers' listener (common/loop_listener.h): the receive
// thread that takes the last command of step k advances the arm and publishes state k + 1, so no
// thread is woken in between. The main thread keeps the clock, under the listener's lock: the
// soft and loss timeouts, a rejoining controller's resends, the stop signal. Free-run keeps its
// period on the main thread and takes the commands there.
class PlantRun : public dds::LoopListener::Target {
 public:
  PlantRun(dds::Participant& p, dds::LoopListener& listener, dds::StatusPublisher& status,
           const contract::ReceivedScenario& rs, const PlantConfig& own,
           const PlantNodeOptions& options)
      : p_(p),
        listener_(listener),
        status_(status),
        cfg_(rs.basics),
        own_(own),
        run_id_(rs.sample.run_id()),
        freerun_(rs.freerun()),
        options_(options),
        n_(cfg_.joint_count()),
        plant_(cfg_.arm, own_.q0, own_.qdot0, own_.initial_payload_kg),
        sensor_({own_.measurement.q_noise_rad, own_.measurement.qdot_noise_rad_s,
                 own_.measurement.q_quantum_rad, cfg_.seed}),
        hold_(own_.safe_hold, n_, freerun_),
        barrier_(barrier_params(n_, options, own_)),
        stats_(cfg_.steps, n_, freerun_ ? cfg_.dt() * 1e6 : 0.0) {
    state_writer_ = p_.writer(p_.topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic),
                              dds::loop_writer_qos());
    fdds::Topic* joint_topic = p_.topic<msg::JointStatePubSubType>(dds::kJointStateTopic);
    joint_writers_.reserve(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      joint_writers_.push_back(
          p_.writer(joint_topic, dds::joint_state_writer_qos(), dds::joint_partition(i + 1)));
    }
    // Keep all: every command is taken and checked (a flood on a joint's instance cannot push
    // the owner's command out of a keep-last history before the gate sees it).
    fdds::DataReaderQos command_qos = dds::loop_reader_qos(true);
    if (freerun_) dds::set_deadline(command_qos, 3 * period());
    // One reader per joint, each in its joint's partition (access control grants controller i
    // that partition only).
    fdds::Topic* command_topic = p_.topic<msg::JointCommandPubSubType>(dds::kCommandTopic);
    command_readers_.reserve(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      command_readers_.push_back(
          p_.reader(command_topic, command_qos, dds::joint_partition(i + 1)));
    }
    event_reader_ = p_.reader(p_.topic<msg::ScenarioEventPubSubType>(dds::kEventTopic),
                              dds::event_reader_qos());
    stats_writer_ = p_.writer(p_.topic<msg::LoopStatisticsPubSubType>(dds::kLoopStatisticsTopic),
                              dds::statistics_writer_qos());
    status_reader_ = p_.reader(p_.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                               dds::status_reader_qos());
    status_watch_ = std::make_unique<dds::StatusWatch>(status_reader_);
    std::random_device rd;
    state_.plant_run_id((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
    gate_ = std::make_unique<CommandGate>(n_, run_id_, cfg_.torque_limit, freerun_);
  }

  int run() {
    // Ready: every controller's command writer and state reader, and the supervisor, matched.
    const bool matched = dds::wait_until(
        [&] {
          return command_writers_matched() == n_ && joint_readers_matched() == n_ &&
                 publication_matches(state_writer_) >= cfg_.plant_state_readers;
        },
        [] { return stop_requested(); }, options_.ready_timeout);
    if (!matched) {
      return fail(stop_requested()
                      ? "stopped before the run started"
                      : "not every controller matched within " +
                            std::to_string(options_.ready_timeout.count() / 1000) +
                            " s: command writers " + std::to_string(command_writers_matched()) +
                            "/" + std::to_string(n_) + ", joint-state readers " +
                            std::to_string(joint_readers_matched()) + "/" + std::to_string(n_) +
                            ", plant-state readers " +
                            std::to_string(publication_matches(state_writer_)) + "/" +
                            std::to_string(cfg_.plant_state_readers));
    }
    status_.publish(msg::PARTICIPANT_READY, run_id_);
    spdlog::info("plant: ready ({} joints, {} steps, {})", n_, cfg_.steps,
                 freerun_ ? "freerun" : "lockstep");
    if (!dds::wait_until([&] { return drain_events(); }, [] { return stop_requested(); },
                         options_.ready_timeout)) {
      return fail(stop_requested() ? "stopped before the run started"
                                   : "no run start from the supervisor");
    }
    if (joined_late_) {
      // Reported under run id 0: the run's plant is another process, and this status (same
      // participant name) must not read as that plant failing.
      const std::string why =
          "run " + std::to_string(run_id_) +
          " is under way with another plant process: a plant cannot join a "
          "run mid-way (the arm's state went with the old one); start a new run";
      spdlog::error("plant: {}", why);
      status_.publish(msg::PARTICIPANT_FAILED, 0, 0, why);
      return 1;
    }
    status_.publish(msg::PARTICIPANT_RUNNING, run_id_);
    const int rc = freerun_ ? loop_freerun() : loop_lockstep();
    if (rc != 0) return rc;
    publish_state(cfg_.steps);  // state N carries the torque of the last step
    publish_statistics(true);
    const auto ack = to_duration(std::chrono::seconds(2));
    state_writer_->wait_for_acknowledgments(ack);
    stats_writer_->wait_for_acknowledgments(ack);
    status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(cfg_.steps));
    spdlog::info("plant: done, {} steps", cfg_.steps);
    return 0;
  }

 private:
  std::chrono::microseconds period() const {
    return std::chrono::microseconds(static_cast<std::int64_t>(std::llround(cfg_.dt() * 1e6)));
  }

  int fail(const std::string& message) {
    spdlog::error("plant: {}", message);
    status_.publish(msg::PARTICIPANT_FAILED, run_id_, static_cast<std::uint32_t>(k_), message);
    return 1;
  }

  // Takes new events; returns true once the run-start event has been seen.
  bool drain_events() {
    msg::ScenarioEvent e;
    while (dds::take_valid(event_reader_, e)) {
      if (e.run_id() != run_id_) continue;
      if (e.kind() == msg::EVENT_RUN_START) {
        started_ = true;
        // Started with another plant process: this one was started again mid-run.
        if (e.value() != static_cast<double>(status_.instance())) joined_late_ = true;
      }
      if (e.kind() == msg::EVENT_PAYLOAD_MASS) pending_.push_back(e);
    }
    return started_;
  }

  // Applies the payload events due at step k (late ones at once, with a warning).
  void apply_events(std::uint64_t k) {
    if (pending_.empty()) return;
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->effective_step() <= k) {
        if (it->effective_step() < k) {
          spdlog::warn("plant: event {} for step {} arrived late, applied at step {}",
                       it->event_id(), it->effective_step(), k);
        }
        if (!plant_.set_payload(it->value())) {
          spdlog::warn("plant: event {}: payload {} kg rejected", it->event_id(), it->value());
        }
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }

  void publish_state(std::uint64_t k) {
    const PlantState& s = plant_.state();
    state_.run_id(run_id_);
    state_.step(static_cast<std::uint32_t>(k));
    state_.time(static_cast<double>(k) * cfg_.dt());
    state_.joint_count(static_cast<std::uint16_t>(n_));
    for (int i = 0; i < n_; ++i) {
      state_.q()[static_cast<std::size_t>(i)] = q_meas_[i];
      state_.qdot()[static_cast<std::size_t>(i)] = qdot_meas_[i];
      state_.q_true()[static_cast<std::size_t>(i)] = s.q[i];
      state_.qdot_true()[static_cast<std::size_t>(i)] = s.qdot[i];
      state_.torque_prev()[static_cast<std::size_t>(i)] = k == 0 ? 0.0 : tau_[i];
      state_.last_command_step()[static_cast<std::size_t>(i)] =
          static_cast<std::uint32_t>(hold_.last_command_step(i));
    }
    state_.safe_hold_mask(k == 0 ? 0u : hold_.hold_mask());
    state_.lost_mask(k == 0 ? 0u : hold_.lost_mask());
    state_.payload_mass(s.payload_kg);
    if (!state_writer_->write(&state_) && !recorder_drop_warned_) {
      // A reliable reader held the keep-all history full for max_blocking_time: this step's
      // record is lost (the supervisor names the step). Said once; rare by construction.
      recorder_drop_warned_ = true;
      spdlog::warn("plant: step {}: PlantState not sent (a recorder did not keep up for 2 s)", k);
    }
  }

  // Measures and publishes state k (each joint's JointState, then PlantState).
  void publish_step(std::uint64_t k) {
    const PlantState& s = plant_.state();
    sensor_.measure(s.q, s.qdot, q_meas_, qdot_meas_);
    // The controllers' states first: they are the loop's critical path; the recorder's
    // PlantState after them.
    published_ns_ = wall_now_ns();
    for (int i = 0; i < n_; ++i) {
      joint_.joint(static_cast<std::uint16_t>(i + 1));
      joint_.run_id(run_id_);
      joint_.step(static_cast<std::uint32_t>(k));
      joint_.q(q_meas_[i]);
      joint_.qdot(qdot_meas_[i]);
      joint_writers_[static_cast<std::size_t>(i)]->write(&joint_);
    }
    publish_state(k);
  }

  // Takes every command received and passes each through the gate (command_gate.h): accepted
  // ones set the joint's torque (freerun: the newest wins). Sets the bit of each joint with an
  // accepted command for step k.
  void take_commands(std::uint64_t k, std::uint32_t& have_mask) {
    for (int channel = 1; channel <= n_; ++channel) take_commands_of(channel, k, have_mask);
  }

  // The same for the reader of one joint's partition (`channel`, 1-based).
  void take_commands_of(int channel, std::uint64_t k, std::uint32_t& have_mask) {
    fdds::SampleInfo info;
    fdds::DataReader* reader = command_readers_[static_cast<std::size_t>(channel - 1)];
    while (reader->take_next_sample(&command_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::uint64_t step = command_.step();
      if (gate_->check(command_.run_id(), command_.joint(), step, command_.torque(),
                       dds::writer_id(info.publication_handle), k, channel) != Rejection::kNone) {
        continue;
      }
      const int j = command_.joint() - 1;
      hold_.command(j, step, command_.torque());
      if (step == k) {
        have_mask |= 1u << j;
        stats_.add_latency(static_cast<double>(info.reception_timestamp.to_ns() - published_ns_) *
                           1e-3);
      }
      if (freerun_) stats_.add_command_age(k - step);
    }
  }

  // Lockstep: the main thread starts step 0 and then keeps the clock; the listener (on_samples)
  // and the loss timeout complete the steps (progress).
  int loop_lockstep() {
    tau_ = JointVector::Zero(n_);
    k_ = 0;
    const dds::ListeningScope scope(listener_, *this, command_readers_);
    auto lock = listener_.lock();
    if (begin_step()) progress();
    while (!finished_) {
      // Wakes at the end of the run, else when the clock of the step under way may have
      // something to say (a step that started later only moves that moment later).
      listener_.wait_for(lock, barrier_.next_check(Clock::now()));
      if (finished_) break;
      if (stop_requested()) {
        end_run(fail("stopped at step " + std::to_string(k_)));  // no callback steps on
        break;
      }
      check_step_clock(Clock::now());
    }
    return result_;
  }

  // The listener's call (its lock held): one joint's new commands; maybe the step is complete.
  void on_samples(fdds::DataReader* reader) override {
    if (finished_) return;
    for (int channel = 1; channel <= n_; ++channel) {
      if (command_readers_[static_cast<std::size_t>(channel - 1)] == reader) {
        std::uint32_t answered = 0;
        take_commands_of(channel, k_, answered);
        barrier_.answered_joints(answered);
        break;
      }
    }
    progress();
  }

  // Starts step k_: events due, the others' status, state k_ out; what it waits for. False if
  // the run must end (result_ says how).
  bool begin_step() {
    const Clock::time_point start = Clock::now();
    drain_events();
    apply_events(k_);
    // The others' status: each call asks Fast DDS for the state writer's matches (a lock), so
    // every 64 steps, and at every step while a joint is lost (its controller's return).
    if ((k_ % kPeerWatchSteps) == 0 || hold_.lost_mask() != 0) {
      if (const std::string why = watch_peers(); !why.empty()) {
        end_run(fail(why));
        return false;
      }
    }
    publish_step(k_);
    // Wait for every joint that is live, or lost with its controller back (rejoining).
    barrier_.begin_step(k_, hold_.lost_mask(), start);
    return true;
  }

  // Completes every step whose expected commands are in (several if every joint is lost).
  void progress() {
    while (!finished_ && barrier_.complete()) {
      barrier_.finish_step();
      advance(k_);
      stats_.add_step(Clock::now());
      if (stats_.window_due()) publish_statistics(false);
      if (++k_ == cfg_.steps) {
        end_run(0);
        return;
      }
      if (!begin_step()) return;
    }
  }

  void end_run(int result) {
    result_ = result;
    finished_ = true;
    listener_.notify();
  }

  // The main thread's look at the clock of step k_ (the lock held): what the barrier decided
  // (lockstep_barrier.h) carried out: the end of the run, the loss of a joint that does not
  // answer in time, a rejoining controller's resend, the soft warning.
  void check_step_clock(Clock::time_point now) {
    const BarrierActions a = barrier_.check_clock(now);
    if (a.loss_timeout) {
      if (a.end_run) {
        end_run(fail("no command from joint " + joints_of(a.missing) + " for step " +
                     std::to_string(k_) + " within " +
                     std::to_string(barrier_.params().loss_timeout.count()) +
                     " ms (faults.on_loss: end)"));
        return;
      }
      for (int i = 0; i < n_; ++i) {
        if (!(a.missing & (1u << i))) continue;
        if (a.late_rejoiners & (1u << i)) {
          spdlog::warn("plant: joint {}: its restarted controller did not answer step {}", i + 1,
                       k_);
        } else {
          hold_.lose(i, k_);
        }
      }
      progress();  // the step goes on without them
      return;
    }
    if (a.resend != 0) republish_joint_states(a.resend);
    if (a.soft_timeout) {
      stats_.add_soft_timeout();
      spdlog::warn("plant: step {}: waiting for commands longer than {} ms", k_,
                   options_.soft_timeout.count());
    }
  }

  static LockstepBarrierParams barrier_params(int n, const PlantNodeOptions& o,
                                              const PlantConfig& own) {
    LockstepBarrierParams p;
    p.joints = n;
    p.soft_timeout = o.soft_timeout;
    p.loss_timeout = own.lockstep_timeout_s
                         ? std::chrono::milliseconds(std::llround(*own.lockstep_timeout_s * 1000.0))
                         : o.hard_timeout;
    p.end_run_on_loss = own.safe_hold.end_run_on_loss;
    return p;
  }

  // Safe hold and the RK4 step: the torque for [t_k, t_k+1) per joint (safe_hold.h), logged
  // when a joint changes mode; a lost joint's ownership is released for its next controller.
  void advance(std::uint64_t k) {
    const std::uint32_t changed = hold_.apply(k, plant_.state().qdot, tau_);
    if (changed != 0) report_transitions(changed, k);
    plant_.step(tau_);
  }

  void report_transitions(std::uint32_t changed, std::uint64_t k) {
    for (int i = 0; i < n_; ++i) {
      if (!(changed & (1u << i))) continue;
      switch (hold_.mode(i)) {
        case JointMode::kLost:
          gate_->release(i + 1);
          spdlog::warn("plant: joint {} lost at step {} (newest command for step {}): {} applied",
                       i + 1, k, hold_.last_command_step(i),
                       fallback_name(own_.safe_hold.fallback));
          break;
        case JointMode::kHandover:
          spdlog::warn("plant: joint {}: controller back at step {}, ramping over {} steps", i + 1,
                       k, own_.safe_hold.ramp_steps);
          break;
        case JointMode::kLive:
          spdlog::info("plant: joint {}: controller in charge again from step {}", i + 1, k);
          break;
      }
    }
  }

  // Joints whose partition has at least one command writer matched (its controller).
  int joint_readers_matched() const {
    int n = 0;
    for (fdds::DataWriter* w : joint_writers_) n += publication_matches(w) >= 1 ? 1 : 0;
    return n;
  }

  int command_writers_matched() const {
    int n = 0;
    for (fdds::DataReader* r : command_readers_) n += subscription_matches(r) >= 1 ? 1 : 0;
    return n;
  }

  static std::string joints_of(std::uint32_t mask) {
    std::string out;
    for (int i = 0; i < 32; ++i) {
      if (mask & (1u << i)) out += (out.empty() ? "" : ", ") + std::to_string(i + 1);
    }
    return out;
  }

  void republish_joint_states(std::uint32_t mask) {
    for (int i = 0; i < n_; ++i) {
      if (!(mask & (1u << i))) continue;
      joint_.joint(static_cast<std::uint16_t>(i + 1));
      joint_.run_id(run_id_);
      joint_.step(static_cast<std::uint32_t>(k_));
      joint_.q(q_meas_[i]);
      joint_.qdot(qdot_meas_[i]);
      joint_writers_[static_cast<std::size_t>(i)]->write(&joint_);
    }
  }

  // Status of the others: the supervisor gone ends the run (nothing would record it); a lost
  // joint's controller that reports READY again is rejoining (lockstep waits for it). Returns
  // why the run must end, or "".
  std::string watch_peers() {
    // The recorder's PlantState reader gone (unmatched: its participant's lease ran out) is the
    // supervisor gone as well, whichever of the two Fast DDS reports first.
    if (publication_matches(state_writer_) < cfg_.plant_state_readers) {
      return "the supervisor vanished at step " + std::to_string(k_) +
             " (its state reader is gone): run ended (a real drive would brake here)";
    }
    while (status_watch_->next(peer_, gone_)) {
      if (!gone_.empty()) {
        if (gone_.name == "supervisor") {
          return "the supervisor vanished at step " + std::to_string(k_) +
                 ": run ended (a real drive would brake here)";
        }
        continue;
      }
      if (peer_.run_id() != run_id_) continue;
      const std::string who = peer_.participant().to_string();
      if (who.rfind("controller-", 0) == 0 && peer_.state() == msg::PARTICIPANT_READY) {
        const int j = std::atoi(who.c_str() + 11) - 1;
        if (j >= 0 && j < n_ && hold_.mode(j) == JointMode::kLost) {
          barrier_.rejoin(j);
          spdlog::info("plant: step {}: controller of joint {} is back (pid {})", k_, j + 1,
                       peer_.pid());
        }
      }
      if (who == "supervisor" && peer_.state() == msg::PARTICIPANT_FAILED) {
        return "the supervisor failed: " + peer_.message().to_string();
      }
    }
    return "";
  }

  int loop_freerun() {
    tau_ = JointVector::Zero(n_);
    const auto p = std::chrono::duration_cast<std::chrono::nanoseconds>(period());
    timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (k_ = 0; k_ < cfg_.steps; ++k_) {
      if (stop_requested()) return fail("stopped at step " + std::to_string(k_));
      drain_events();
      apply_events(k_);
      if ((k_ % kPeerWatchSteps) == 0) {  // the others' status (128 ms at 500 Hz)
        if (const std::string why = watch_peers(); !why.empty()) return fail(why);
      }
      publish_step(k_);
      // Sleep to the end of the period (absolute: no drift), then apply the newest commands.
      next.tv_nsec += static_cast<long>(p.count());
      while (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec now;
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t late_ns =
          (now.tv_sec - next.tv_sec) * 1000000000LL + (now.tv_nsec - next.tv_nsec);
      if (late_ns > p.count() / 2) stats_.add_missed_deadline();
      stats_.add_step(Clock::now());  // the period between wake-ups, as the OS floor's
      std::uint32_t have = 0;
      take_commands(k_, have);
      advance(k_);
      if (stats_.window_due()) publish_statistics(false);
    }
    return 0;
  }

  void publish_statistics(bool whole_run) {
    msg::LoopStatistics s = stats_.sample(whole_run);
    s.rejected_wrong_run(static_cast<std::uint32_t>(gate_->count(Rejection::kWrongRun)));
    s.rejected_joint(static_cast<std::uint32_t>(gate_->count(Rejection::kJoint)));
    s.rejected_non_finite(static_cast<std::uint32_t>(gate_->count(Rejection::kNonFinite)));
    s.rejected_over_limit(static_cast<std::uint32_t>(gate_->count(Rejection::kOverLimit)));
    s.rejected_stale(static_cast<std::uint32_t>(gate_->count(Rejection::kStale)));
    s.rejected_future(static_cast<std::uint32_t>(gate_->count(Rejection::kFuture)));
    s.rejected_foreign_writer(static_cast<std::uint32_t>(gate_->count(Rejection::kForeignWriter)));
    s.participant(whole_run ? "plant-run" : "plant");
    s.run_id(run_id_);
    stats_writer_->write(&s);
  }

  dds::Participant& p_;
  dds::LoopListener& listener_;
  dds::StatusPublisher& status_;
  const contract::RunBasics& cfg_;
  const PlantConfig& own_;  // the plant's part of the run
  std::uint64_t run_id_;
  bool freerun_;
  PlantNodeOptions options_;
  int n_;
  Plant plant_;
  Sensor sensor_;
  SafeHold hold_;
  LockstepBarrier barrier_;  // lockstep: which joints step k_ awaits, and its clock
  LoopStatisticsAccumulator stats_;
  bool recorder_drop_warned_ = false;
  fdds::DataWriter* state_writer_ = nullptr;
  std::vector<fdds::DataWriter*> joint_writers_;  // [i]: joint i + 1's partition
  fdds::DataWriter* stats_writer_ = nullptr;
  std::vector<fdds::DataReader*> command_readers_;  // [i]: joint i + 1's partition
  fdds::DataReader* event_reader_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  msg::ParticipantStatus peer_;
  std::unique_ptr<dds::StatusWatch> status_watch_;
  dds::StatusWatch::Gone gone_;
  bool started_ = false;
  bool joined_late_ = false;
  std::vector<msg::ScenarioEvent> pending_;
  std::uint64_t k_ = 0;
  // Lockstep (the listener's lock held for these and barrier_):
  bool finished_ = false;  // the run ended (result_: 0, or fail's)
  int result_ = 0;
  JointVector q_meas_, qdot_meas_, tau_;
  std::int64_t published_ns_ = 0;
  std::unique_ptr<CommandGate> gate_;
  msg::PlantState state_;
  msg::JointState joint_;
  msg::JointCommand command_;
};

}  // namespace

int run_plant_node(const PlantNodeOptions& options) {
  dds::LoopListener listener;  // outlives the participant's readers (loop_listener.h)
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
  PlantRun run(participant, listener, status, *received, own, options);
  const int rc = run.run();
  status.flush();
  return rc;
}

}  // namespace armloop::plant
