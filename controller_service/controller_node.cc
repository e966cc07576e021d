#include "controller_service/controller_node.h"

#include <spdlog/spdlog.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/errors.h"
#include "common/loop_listener.h"
#include "common/stop_signal.h"
#include "controller_service/controller_config.h"
#include "controller_service/controller_setup.h"
#include "controller_service/joint_inputs.h"
#include "controller_service/neuro_pid.h"
#include "controller_service/weights_io.h"
#include "run_contract/scenario_channel.h"

namespace armloop::controller {

namespace {

namespace fdds = eprosima::fastdds::dds;
using dds::publication_matches;
using dds::subscription_matches;
using dds::to_duration;

// The decentralized controller answers each state inside its state reader's listener
// (common/loop_listener.h): Fast DDS's receive thread takes the state and writes the command.
// The main thread watches the others' status, the stop signal and the idle timeout, under the
// listener's lock. A centralized controller also needs the PlantState of the same step, which
// arrives on that same receive thread: it answers on the main thread.
class ControllerRun : public dds::LoopListener::Target {
 public:
  ControllerRun(dds::Participant& p, dds::LoopListener& listener, dds::StatusPublisher& status,
                const contract::ReceivedScenario& rs, const ControllerSpec& spec,
                const ControllerNodeOptions& options)
      : p_(p),
        listener_(listener),
        status_(status),
        cfg_(rs.basics),
        run_id_(rs.sample.run_id()),
        options_(options),
        i_(options.joint - 1) {
    const auto& texts = rs.sample.weights_text();
    const std::string* weights =
        static_cast<std::size_t>(i_) < texts.size() && !texts[static_cast<std::size_t>(i_)].empty()
            ? &texts[static_cast<std::size_t>(i_)]
            : nullptr;
    controller_ = build_controller(cfg_, spec, i_, weights);
    centralized_ = spec.centralized();

    // Its own joint's partition only: the scheme is decentralized (docs/interfaces.md).
    fdds::Topic* joint_topic = p_.topic<msg::JointStatePubSubType>(dds::kJointStateTopic);
    // Every state, in order (keep all): the controller's delay lines (eq. 2) need consecutive
    // steps, and in freerun a late answer is still recorded; the plant uses the newest one.
    state_reader_ =
        p_.reader(joint_topic, dds::loop_reader_qos(true), dds::joint_partition(options.joint));
    if (centralized_) {
      arm_reader_ = p_.reader(p_.topic<msg::PlantStatePubSubType>(dds::kPlantStateTopic),
                              dds::loop_reader_qos(true));
    }
    fdds::DataWriterQos command_qos = dds::loop_writer_qos();
    if (rs.freerun()) {
      dds::set_deadline(
          command_qos,
          3 * std::chrono::microseconds(static_cast<std::int64_t>(std::llround(cfg_.dt() * 1e6))));
    }
    command_writer_ = p_.writer(p_.topic<msg::JointCommandPubSubType>(dds::kCommandTopic),
                                command_qos, dds::joint_partition(options.joint));
    checkpoint_writer_ = p_.writer(p_.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointTopic),
                                   dds::durable_writer_qos());
    fdds::Topic* store_topic = p_.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointStoreTopic);
    // Not content-filtered: Fast DDS 2.9 crashed in writer-side filtering of this type (a
    // sequence member; seen in the supervisor, DynamicData::clear_all_values). Every joint's
    // checkpoint arrives, a few per second; this controller takes its own.
    store_reader_ = p_.reader(store_topic, dds::durable_reader_qos());
    // The snapshot buffer, sized once: periodic checkpoints copy into it without allocating.
    checkpoint_.state().resize(controller_->state_size());
    checkpoint_.controller(controller_->name().substr(0, 32));
    checkpoint_.joint(static_cast<std::uint16_t>(options.joint));
    checkpoint_.run_id(run_id_);
    for (const contract::FaultSpec& f : cfg_.fault_script) {
      if (f.joint == options.joint && (f.kind == contract::FaultSpec::Kind::kDropCommands ||
                                       f.kind == contract::FaultSpec::Kind::kDelayCommands)) {
        if (windows_.size() < flushed_.size()) windows_.push_back(f);
      }
    }
    status_reader_ = p_.reader(p_.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                               dds::status_reader_qos());
    status_watch_ = std::make_unique<dds::StatusWatch>(status_reader_);
    std::random_device rd;
    command_.controller_run_id((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
    arm_.q = JointVector::Zero(cfg_.joint_count());
    arm_.qdot = JointVector::Zero(cfg_.joint_count());
  }

  int run() {
    // Ready: the plant's state writer, and the plant and the supervisor as command readers.
    const bool matched = dds::wait_until(
        [&] {
          return subscription_matches(state_reader_) >= 1 &&
                 (!centralized_ || subscription_matches(arm_reader_) >= 1) &&
                 publication_matches(command_writer_) >= 2;
        },
        [] { return stop_requested(); }, options_.ready_timeout);
    if (!matched) {
      return fail(stop_requested()
                      ? "stopped before the run started"
                      : "the plant or the supervisor did not match within " +
                            std::to_string(options_.ready_timeout.count() / 1000) + " s");
    }
    spdlog::debug("{}: matched after {:.3f} s", status_.name(), since_start());
    resume_if_restarted();
    // Listening from before READY: the plant sends this run's states (or, to a controller that
    // rejoins, sends them again) only once it has seen READY, so none can slip past unheard.
    last_state_ = std::chrono::steady_clock::now();
    const bool listening = !centralized_;
    std::vector<fdds::DataReader*> listened;
    if (listening) listened.push_back(state_reader_);
    {
      const dds::ListeningScope scope(listener_, *this, listened);
      status_.publish(msg::PARTICIPANT_READY, run_id_);
      spdlog::info("{}: ready ({})", status_.name(), controller_->name());
      while (true) {
        if (listening) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        } else {
          state_reader_->wait_for_unread_message(to_duration(std::chrono::milliseconds(50)));
        }
        const auto lock = listener_.lock();
        // Never a take on the state reader while listening: Fast DDS calls the listener with
        // that reader's lock held, and the listener then waits for this one.
        if (!listening) take_states();
        if (stop_requested()) return fail("stopped at step " + std::to_string(steps_));
        // Quiet for a while (every state answered): the plant may be done, or gone.
        const auto now = std::chrono::steady_clock::now();
        if (now - last_state_ < std::chrono::milliseconds(50)) continue;
        if (plant_finished()) break;
        if (failed_) return 1;
        if (now - last_state_ > options_.idle_timeout) {
          return fail("no state from the plant for " +
                      std::to_string(options_.idle_timeout.count() / 1000) + " s");
        }
      }
    }
    publish_checkpoint(true);
    const auto ack = to_duration(std::chrono::seconds(2));
    // The supervisor must hold the last commands (their diagnostics are in the record) and the
    // checkpoint. The plant has used every command, and may be gone: a killed plant's reader
    // stays matched until its lease ends, hence the bound.
    command_writer_->wait_for_acknowledgments(ack);
    checkpoint_writer_->wait_for_acknowledgments(ack);
    status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(steps_));
    spdlog::info("{}: done, {} steps", status_.name(), steps_);
    return 0;
  }

 private:
  // The listener's call (its lock held): the new states of this joint, answered in order.
  void on_samples(fdds::DataReader* /*reader*/) override { take_states(); }

  void take_states() {
    while (dds::take_valid(state_reader_, state_)) {
      if (state_.run_id() != run_id_ || state_.joint() != options_.joint) continue;
      // A state sent again (the plant re-sends to a rejoining controller) or older than the
      // resume point: answered already.
      if (answered_ && state_.step() < steps_) continue;
      last_state_ = std::chrono::steady_clock::now();
      if (steps_ == 0) status_.publish(msg::PARTICIPANT_RUNNING, run_id_);  // once
      answer(state_);
    }
  }

  double since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - options_.started)
        .count();
  }

  int fail(const std::string& message) {
    spdlog::error("{}: {}", status_.name(), message);
    status_.publish(msg::PARTICIPANT_FAILED, run_id_, static_cast<std::uint32_t>(steps_), message);
    return 1;
  }

  // A controller started again while its run is under way (the plant's status says RUNNING)
  // takes up the latest checkpoint the supervisor holds for its joint: weights, gains, delay
  // lines, PID memory. None (or one that does not fit): the scenario's initial state, said loud.
  void resume_if_restarted() {
    // The plant's latest status is durable: it arrives right after matching, if the plant is up.
    dds::wait_until(
        [&] {
          plant_finished();
          return plant_seen_ || failed_;
        },
        [] { return stop_requested(); }, std::chrono::milliseconds(300));
    spdlog::debug("{}: plant status after {:.3f} s", status_.name(), since_start());
    if (!plant_running_) return;
    msg::JointCheckpoint c, sample;
    bool found = false;
    dds::wait_until(
        [&] {
          while (dds::take_valid(store_reader_, sample)) {  // every joint's: keep this one's
            if (sample.run_id() == run_id_ && sample.joint() == options_.joint) {
              c = sample;
              found = true;
            }
          }
          return found;
        },
        [] { return stop_requested(); }, std::chrono::seconds(2));
    if (!found) {
      spdlog::warn(
          "{}: restarted mid-run, but no checkpoint of run {:016x} is held: starting from "
          "the scenario's initial state",
          status_.name(), run_id_);
      return;
    }
    if (c.controller() != checkpoint_.controller() ||
        !controller_->restore_state(c.state().data(), c.state().size())) {
      spdlog::warn(
          "{}: the checkpoint of step {} ({}, {} values) does not fit {} ({} values): "
          "starting from the initial state",
          status_.name(), c.step(), c.controller().to_string(), c.state().size(),
          controller_->name(), controller_->state_size());
      return;
    }
    steps_ = c.step();
    answered_ = true;
    spdlog::warn(
        "{}: restarted mid-run: resumed from the checkpoint of step {} ({:.3f} s after "
        "start)",
        status_.name(), c.step(), since_start());
  }

  // The plant published DONE (the run is over) or FAILED (this process ends too).
  bool plant_finished() {
    msg::ParticipantStatus s;
    dds::StatusWatch::Gone gone;
    while (status_watch_->next(s, gone)) {
      if (!gone.empty()) {
        // The run's plant: the one that is running it (another one may come and go).
        if (gone.name == "plant" && gone.instance == plant_instance_ && !plant_done_ && !failed_) {
          fail("the plant vanished (its status lost liveliness)");
          failed_ = true;
        }
        continue;
      }
      if (s.participant() != "plant") continue;
      plant_seen_ = true;
      if (s.run_id() != run_id_) continue;
      if (s.state() == msg::PARTICIPANT_RUNNING) {
        plant_running_ = true;
        plant_instance_ = s.instance();
      }
      if (plant_instance_ != 0 && s.instance() != plant_instance_) continue;  // not the run's plant
      if (s.state() == msg::PARTICIPANT_DONE) plant_done_ = true;
      if (s.state() == msg::PARTICIPANT_FAILED) {
        fail("the plant failed: " + s.message().to_string());
        failed_ = true;
      }
    }
    return plant_done_;
  }

  // One step: the whole arm's measured state for a centralized controller (the PlantState of
  // the same step), the reference, the controller, the command with its diagnostics.
  void answer(const msg::JointState& js) {
    const std::uint64_t k = js.step();
    if (centralized_ && !read_arm(k)) return;
    arm_.q[i_] = js.q();
    arm_.qdot[i_] = js.qdot();
    sample_reference(cfg_, k, arm_, q_d_next_);
    const JointOutput out = controller_->step(joint_input(k, i_, arm_, q_d_next_));
    command_.joint(static_cast<std::uint16_t>(options_.joint));
    command_.run_id(run_id_);
    command_.step(static_cast<std::uint32_t>(k));
    // Limited here as the in-process runner limits it: the plant refuses what exceeds the limit.
    command_.torque(cfg_.applied_torque(out.u));
    msg::StepDiagnostics& d = command_.diagnostics();
    d.q_hat_next(out.q_hat_next);
    d.model_error(out.model_error);
    d.command_error(out.command_error);
    d.k1(out.k1);
    d.k2(out.k2);
    d.k3(out.k3);
    d.adaptation_active(out.adaptation_active);
    d.model_sensitivity(out.model_sensitivity);
    d.guard_events(controller_->guard_events());
    send_command(k);
    steps_ = k + 1;
    answered_ = true;
    if (steps_ % cfg_.checkpoint_period_steps == 0) publish_checkpoint(false);
  }

  // Sends command_ (for step k), unless a scripted window drops or delays it (faults.script).
  void send_command(std::uint64_t k) {
    for (const contract::FaultSpec& w : windows_) {
      if (k < w.step || k >= w.step + w.window_steps) continue;
      if (w.kind == contract::FaultSpec::Kind::kDropCommands) return;
      delayed_[k % delayed_.size()] = command_;  // sent when step k + delay_steps is answered
      if (k >= w.step + w.delay_steps) {
        command_writer_->write(&delayed_[(k - w.delay_steps) % delayed_.size()]);
      }
      return;
    }
    // Past a delay window: what is still held goes out now, oldest first.
    for (const contract::FaultSpec& w : windows_) {
      if (w.kind != contract::FaultSpec::Kind::kDelayCommands || flushed_[&w - &windows_[0]] ||
          k < w.step + w.window_steps) {
        continue;
      }
      flushed_[&w - &windows_[0]] = true;
      const std::uint64_t end = w.step + w.window_steps;
      for (std::uint64_t s = end > w.delay_steps ? end - w.delay_steps : 0; s < end; ++s) {
        if (s >= w.step) command_writer_->write(&delayed_[s % delayed_.size()]);
      }
    }
    command_writer_->write(&command_);
  }

  // Waits (bounded) for the PlantState of step k: it is written just before the JointStates.
  bool read_arm(std::uint64_t k) {
    for (int tries = 0; tries < 1000; ++tries) {
      msg::PlantState& s = plant_state_;
      while (dds::take_valid(arm_reader_, s)) {
        if (s.run_id() == run_id_ && s.step() == k) {
          for (int j = 0; j < cfg_.joint_count(); ++j) {
            arm_.q[j] = s.q()[static_cast<std::size_t>(j)];
            arm_.qdot[j] = s.qdot()[static_cast<std::size_t>(j)];
          }
          return true;
        }
      }
      arm_reader_->wait_for_unread_message(to_duration(std::chrono::milliseconds(1)));
    }
    spdlog::error("{}: no PlantState for step {}", status_.name(), k);
    return false;
  }

  // The whole state into the preallocated sample (no allocation), and at the end of the run also
  // the learned weights in text (what save_weights writes).
  void publish_checkpoint(bool final) {
    controller_->save_state(checkpoint_.state().data());
    checkpoint_.step(static_cast<std::uint32_t>(steps_));
    if (final) {
      if (const auto* pid = dynamic_cast<const NeuroPid*>(controller_.get())) {
        checkpoint_.checkpoint_text(format_weights(*pid, options_.joint, cfg_.name));
      }
    }
    checkpoint_writer_->write(&checkpoint_);
  }

  dds::Participant& p_;
  dds::LoopListener& listener_;
  dds::StatusPublisher& status_;
  const contract::RunBasics& cfg_;
  std::uint64_t run_id_;
  ControllerNodeOptions options_;
  int i_;
  std::unique_ptr<JointController> controller_;
  bool centralized_ = false;
  fdds::DataReader* state_reader_ = nullptr;
  fdds::DataReader* arm_reader_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  std::unique_ptr<dds::StatusWatch> status_watch_;
  fdds::DataWriter* command_writer_ = nullptr;
  fdds::DataWriter* checkpoint_writer_ = nullptr;
  fdds::DataReader* store_reader_ = nullptr;
  msg::JointCheckpoint checkpoint_;
  std::vector<contract::FaultSpec> windows_;  // this joint's drop/delay windows
  std::array<bool, 64> flushed_{};            // per window: its delayed commands sent
  std::array<msg::JointCommand, contract::kMaxCommandDelaySteps + 1> delayed_;
  bool answered_ = false;  // steps_ is the next step to answer
  bool plant_seen_ = false, plant_running_ = false;
  std::uint64_t plant_instance_ = 0;  // the run's plant (ParticipantStatus.instance)
  ArmSignals arm_;
  JointVector q_d_next_;
  std::uint64_t steps_ = 0;
  bool plant_done_ = false, failed_ = false;
  msg::JointCommand command_;
  msg::PlantState plant_state_;
  msg::JointState state_;
  std::chrono::steady_clock::time_point last_state_;  // the newest state of this joint taken
};

}  // namespace

int run_controller_node(const ControllerNodeOptions& options) {
  const std::string name = "controller-" + std::to_string(options.joint);
  dds::LoopListener listener;  // outlives the participant's readers (loop_listener.h)
  dds::Participant participant(options.domain, options.profile, "armloop-" + name);
  dds::StatusPublisher status(participant, name);
  spdlog::debug(
      "{}: participant up after {:.3f} s", name,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - options.started).count());
  std::optional<contract::ReceivedScenario> received;
  ControllerSpec spec;
  try {
    received = contract::wait_for_scenario(participant, options.scenario_timeout);
    spdlog::debug(
        "{}: scenario after {:.3f} s", name,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - options.started).count());
    if (options.joint < 1 || options.joint > received->basics.joint_count()) {
      throw ConfigError("--joint " + std::to_string(options.joint) + ": the scenario's arm has " +
                        std::to_string(received->basics.joint_count()) + " joints");
    }
    // This joint's part only: the scheme is decentralized.
    spec = resolve_controller(received->source, received->basics, options.joint - 1);
  } catch (const ConfigError& e) {
    spdlog::error("{}: {}", name, e.what());
    status.publish(msg::PARTICIPANT_FAILED, received ? received->sample.run_id() : 0, 0, e.what());
    status.flush();
    return 2;
  } catch (const std::runtime_error& e) {
    spdlog::error("{}: {}", name, e.what());
    status.publish(msg::PARTICIPANT_FAILED, 0, 0, e.what());
    status.flush();
    return 1;
  }
  try {
    ControllerRun run(participant, listener, status, *received, spec, options);
    const int rc = run.run();
    status.flush();
    return rc;
  } catch (const std::exception& e) {  // a checkpoint that does not fit, DDS refusing an entity
    spdlog::error("{}: {}", name, e.what());
    status.publish(msg::PARTICIPANT_FAILED, received->sample.run_id(), 0, e.what());
    status.flush();
    return 2;
  }
}

}  // namespace armloop::controller
