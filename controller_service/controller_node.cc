#include "controller_service/controller_node.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "common/dds_participant.h"
#include "common/dds_status.h"
#include "common/dds_topics.h"
#include "common/errors.h"
#include "common/loop_listener.h"
#include "common/matched_readers.h"
#include "common/stop_signal.h"
#include "controller_service/checkpoint_keeper.h"
#include "controller_service/command_faults.h"
#include "controller_service/controller_config.h"
#include "controller_service/controller_setup.h"
#include "controller_service/plant_watch.h"
#include "controller_service/step_responder.h"
#include "run_contract/scenario_channel.h"

namespace armloop::controller {

namespace {

namespace fdds = eprosima::fastdds::dds;
using dds::publication_matches;
using dds::subscription_matches;
using dds::to_duration;

// Fast DDS 2.9's DataWriter::write takes a void*, but only serializes what it points to.
template <class Sample>
void write_sample(fdds::DataWriter* writer, const Sample& sample) {
  writer->write(const_cast<Sample*>(&sample));
}

// The checkpoint the supervisor ships for this joint, if any (the scenario's load_weights).
const std::string* weights_text(const contract::ReceivedScenario& rs,
                                const ControllerNodeOptions& options) {
  const auto& texts = rs.sample.weights_text();
  const auto i = static_cast<std::size_t>(options.joint - 1);
  return i < texts.size() && !texts[i].empty() ? &texts[i] : nullptr;
}

// JointCommand.controller_run_id: random per process start.
std::uint64_t random_id() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

// The decentralized controller answers each state inside its state reader's listener
// (common/loop_listener.h): Fast DDS's receive thread takes the state and writes the command.
// The main thread watches the others' status, the stop signal and the idle timeout, under the
// listener's lock. A centralized controller also needs the PlantState of the same step, which
// arrives on that same receive thread: it answers on the main thread.
class ControllerRun : public dds::LoopListener::Target, public CommandOutlet {
 public:
  ControllerRun(dds::Participant& p, dds::MatchedReaders& matched, dds::LoopListener& listener,
                dds::StatusPublisher& status, const contract::ReceivedScenario& rs,
                const ControllerSpec& spec, const ControllerNodeOptions& options)
      : p_(p),
        matched_(matched),
        listener_(listener),
        status_(status),
        cfg_(rs.basics),
        run_id_(rs.sample.run_id()),
        options_(options),
        controller_(build_controller(cfg_, spec, options.joint - 1, weights_text(rs, options))),
        centralized_(spec.centralized()),
        responder_(cfg_, options.joint, run_id_, random_id(), *controller_),
        checkpoints_(*controller_, options.joint, run_id_, cfg_.checkpoint_period_steps),
        faults_(cfg_.fault_script, options.joint),
        plant_(run_id_),
        supervisor_(rs.writer) {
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
                                command_qos, &matched_, dds::joint_partition(options.joint));
    own_writer_ = dds::writer_guid(command_writer_);
    checkpoint_writer_ = p_.writer(p_.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointTopic),
                                   dds::durable_writer_qos());
    fdds::Topic* store_topic = p_.topic<msg::JointCheckpointPubSubType>(dds::kCheckpointStoreTopic);
    // Not content-filtered: Fast DDS 2.9 crashed in writer-side filtering of this type (a
    // sequence member; seen in the supervisor, DynamicData::clear_all_values). Every joint's
    // checkpoint arrives, a few per second; this controller takes its own.
    store_reader_ = p_.reader(store_topic, dds::durable_reader_qos());
    status_reader_ = p_.reader(p_.topic<msg::ParticipantStatusPubSubType>(dds::kStatusTopic),
                               dds::status_reader_qos());
    status_watch_ = std::make_unique<dds::StatusWatch>(status_reader_);
  }

  int run() {
    // Ready: the plant's state writer, and the plant and the supervisor as command readers, by
    // name (matched_readers.h): a count of command readers is met by any reader of this joint's
    // partition (an `armloop echo joint_command` that joined first made it once, and command 0
    // never went to the plant). The plant is the participant whose status says "plant".
    const bool matched = dds::wait_until(
        [&] {
          plant_finished();  // takes the statuses: the plant's participant, or its failure
          return plant_.failed() || plant_.stopped() ||
                 (subscription_matches(state_reader_) >= 1 &&
                  (!centralized_ || subscription_matches(arm_reader_) >= 1) &&
                  commands_reach_plant() && matched_.matched_with(command_writer_, supervisor_));
        },
        [] { return stop_requested(); }, options_.ready_timeout);
    if (plant_.failed()) return 1;
    if (plant_.stopped()) return stopped("the plant was stopped on request before the run started");
    if (!matched && stop_requested()) return stopped("stopped before the run started");
    if (!matched) {
      return fail("not matched within " + std::to_string(options_.ready_timeout.count() / 1000) +
                  " s: the plant's joint state writer " +
                  (subscription_matches(state_reader_) >= 1 ? "yes" : "no") +
                  ", the plant's command reader " + (commands_reach_plant() ? "yes" : "no") +
                  ", the supervisor's command reader " +
                  (matched_.matched_with(command_writer_, supervisor_) ? "yes" : "no"));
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
      // READY with the command writer's GUID: the claim the supervisor accepts (or not) in the
      // ownership handshake; the plant's states then name the writer that owns the joint.
      status_.set_command_writer(own_writer_);
      status_.publish(msg::PARTICIPANT_READY, run_id_);
      spdlog::info("{}: ready ({}, command writer {})", status_.name(), controller_->name(),
                   guid_text(own_writer_));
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
        if (stop_requested()) return stopped("stopped at step " + std::to_string(steps()));
        if (plant_.stopped()) return stopped("the plant was stopped on request");
        claim_again(std::chrono::steady_clock::now());
        // Quiet for a while (every state answered): the plant may be done, or gone.
        const auto now = std::chrono::steady_clock::now();
        if (now - last_state_ < std::chrono::milliseconds(50)) continue;
        if (plant_finished()) break;
        if (plant_.failed()) return 1;
        if (now - last_state_ > options_.idle_timeout) {
          return fail("no state from the plant for " +
                      std::to_string(options_.idle_timeout.count() / 1000) + " s");
        }
      }
    }
    const msg::JointCheckpoint& last =
        checkpoints_.final_snapshot(*controller_, steps(), cfg_.name);
    write_sample(checkpoint_writer_, last);
    // The supervisor must hold the last commands (their diagnostics are in the record) and the
    // final checkpoint. The commands it holds once the plant said DONE (the plant waits for the
    // recorder's complete record first); the checkpoint once its store serves it back. Their
    // word, not an acknowledgement from every matched reader: a reader that never acknowledged
    // held this end 2 s per writer (issue 18). Bounded: the supervisor may be gone.
    wait_until_stored(last);
    status_.publish(msg::PARTICIPANT_DONE, run_id_, static_cast<std::uint32_t>(steps()));
    spdlog::info("{}: done, {} steps", status_.name(), steps());
    return 0;
  }

 private:
  // What the scripted command faults let through (CommandOutlet).
  void write(const msg::JointCommand& command) override { write_sample(command_writer_, command); }

  // The listener's call (its lock held): the new states of this joint, answered in order.
  void on_samples(fdds::DataReader* /*reader*/) override { take_states(); }

  void take_states() {
    while (dds::take_valid(state_reader_, state_)) {
      // Another run's or joint's; or a state sent again (the plant re-sends to a rejoining
      // controller) or older than the resume point: answered already.
      if (!responder_.wants(state_)) continue;
      // A state that names another writer as the joint's owner: this process is not (or not
      // yet: a restarted controller before the supervisor hands the joint over) its controller.
      if (state_.owner() != own_writer_) {
        note_owner(state_.owner());
        continue;
      }
      last_state_ = std::chrono::steady_clock::now();
      waiting_for_owner_ = false;
      if (steps() == 0) status_.publish(msg::PARTICIPANT_RUNNING, run_id_);  // once
      answer(state_);
    }
  }

  // While the states name another writer (a restarted controller before its hand-over), READY is
  // said again every 0.5 s: the claim must reach the supervisor even if the first READY did not
  // (once in 8 lockstep restarts it never arrived, and the joint was never handed back). The
  // supervisor takes the same instance's claim once. Main thread, under the listener's lock.
  void claim_again(std::chrono::steady_clock::time_point now) {
    if (!waiting_for_owner_ || now - last_claim_ < std::chrono::milliseconds(500)) return;
    status_.publish(msg::PARTICIPANT_READY, run_id_);
    last_claim_ = now;
  }

  // Said once per owner seen, not per state (this runs on the receive thread).
  void note_owner(const WriterGuid& owner) {
    waiting_for_owner_ = true;
    if (owner == last_foreign_owner_) return;
    last_foreign_owner_ = owner;
    spdlog::info(
        "{}: joint {} is owned by writer {}, not this one ({}): waiting for the "
        "supervisor to hand it over",
        status_.name(), options_.joint, is_null(owner) ? "(none)" : guid_text(owner),
        guid_text(own_writer_));
  }

  std::uint64_t steps() const { return responder_.steps(); }

  double since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - options_.started)
        .count();
  }

  int fail(const std::string& message) {
    spdlog::error("{}: {}", status_.name(), message);
    status_.publish(msg::PARTICIPANT_FAILED, run_id_, static_cast<std::uint32_t>(steps()), message);
    return 1;
  }

  // Stopped on request (SIGINT, SIGTERM), or its plant was: a stop, not a failure.
  int stopped(const std::string& message) {
    spdlog::info("{}: {} (stop requested)", status_.name(), message);
    status_.publish(msg::PARTICIPANT_STOPPED, run_id_, static_cast<std::uint32_t>(steps()),
                    message);
    return cli::kExitInterrupted;
  }

  // A controller started again while its run is under way (the plant's status says RUNNING)
  // takes up the latest checkpoint the supervisor holds for its joint: weights, gains, delay
  // lines, PID memory. None (or one that does not fit): the scenario's initial state, said loud.
  void resume_if_restarted() {
    // The plant's latest status is durable: it arrives right after matching, if the plant is up.
    dds::wait_until(
        [&] {
          plant_finished();
          return plant_.seen() || plant_.failed();
        },
        [] { return stop_requested(); }, std::chrono::milliseconds(300));
    spdlog::debug("{}: plant status after {:.3f} s", status_.name(), since_start());
    if (!plant_.running()) return;
    msg::JointCheckpoint sample;
    dds::wait_until(
        [&] {
          while (dds::take_valid(store_reader_, sample)) checkpoints_.offer(sample);
          return checkpoints_.has_offer();
        },
        [] { return stop_requested(); }, std::chrono::seconds(2));
    const msg::JointCheckpoint& c = checkpoints_.offered();
    if (!checkpoints_.has_offer()) {
      spdlog::warn(
          "{}: restarted mid-run, but no checkpoint of run {:016x} is held: starting from "
          "the scenario's initial state",
          status_.name(), run_id_);
    } else if (!checkpoints_.restore(*controller_)) {
      spdlog::warn(
          "{}: the checkpoint of step {} ({}, {} values) does not fit {} ({} values): "
          "starting from the initial state",
          status_.name(), c.step(), c.controller().to_string(), c.state().size(),
          controller_->name(), controller_->state_size());
    } else {
      responder_.resume_at(c.step());
      spdlog::warn(
          "{}: restarted mid-run: resumed from the checkpoint of step {} ({:.3f} s after "
          "start)",
          status_.name(), c.step(), since_start());
    }
  }

  // Until the supervisor's checkpoint store serves `sent` back (at most 2 s).
  void wait_until_stored(const msg::JointCheckpoint& sent) {
    msg::JointCheckpoint stored;
    const bool held = dds::wait_until(
        [&] {
          while (dds::take_valid(store_reader_, stored)) {
            if (stored.run_id() == sent.run_id() && stored.joint() == sent.joint() &&
                stored.step() == sent.step() &&
                stored.checkpoint_text() == sent.checkpoint_text()) {
              return true;
            }
          }
          return false;
        },
        [] { return stop_requested(); }, std::chrono::seconds(2));
    if (!held) {
      spdlog::warn("{}: the supervisor did not confirm the final checkpoint within 2 s",
                   status_.name());
    }
  }

  // The command writer is matched with a reader of the plant's participant (any process that
  // said "plant" on armloop/status: a plant started again has another participant).
  bool commands_reach_plant() const {
    for (const WriterGuid& plant : status_watch_->writers_named("plant")) {
      if (matched_.matched_with(command_writer_, plant)) return true;
    }
    return false;
  }

  // The plant published DONE (the run is over) or FAILED (this process ends too).
  bool plant_finished() {
    msg::ParticipantStatus s;
    dds::StatusWatch::Gone gone;
    while (status_watch_->next(s, gone)) {
      const std::optional<std::string> failure =
          gone.empty() ? plant_.on_status(s) : plant_.on_gone(gone.name, gone.instance);
      if (failure) fail(*failure);
    }
    return plant_.done();
  }

  // One step: the whole arm's measured state for a centralized controller (the PlantState of
  // the same step), then the command with its diagnostics, through this joint's scripted faults.
  void answer(const msg::JointState& js) {
    const std::uint64_t k = js.step();
    if (centralized_ && !read_arm(k)) return;
    faults_.send(k, responder_.answer(js), *this);
    if (checkpoints_.due(steps())) {
      write_sample(checkpoint_writer_, checkpoints_.snapshot(*controller_, steps()));
    }
  }

  // Waits (bounded) for the PlantState of step k: it is written just before the JointStates.
  bool read_arm(std::uint64_t k) {
    for (int tries = 0; tries < 1000; ++tries) {
      while (dds::take_valid(arm_reader_, plant_state_)) {
        if (responder_.take_arm(plant_state_, k)) return true;
      }
      arm_reader_->wait_for_unread_message(to_duration(std::chrono::milliseconds(1)));
    }
    spdlog::error("{}: no PlantState for step {}", status_.name(), k);
    return false;
  }

  dds::Participant& p_;
  dds::MatchedReaders& matched_;  // the command writer's matched readers, by participant
  dds::LoopListener& listener_;
  dds::StatusPublisher& status_;
  const contract::RunBasics& cfg_;
  std::uint64_t run_id_;
  ControllerNodeOptions options_;
  std::unique_ptr<JointController> controller_;
  bool centralized_;
  StepResponder responder_;       // state k in, command k out; the steps answered
  CheckpointKeeper checkpoints_;  // the periodic and final snapshots; the resume point
  CommandFaults faults_;          // this joint's drop/delay windows (faults.script)
  PlantWatch plant_;              // the run's plant: under way, done, failed, gone
  WriterGuid supervisor_;         // the scenario's writer: the supervisor's participant
  fdds::DataReader* state_reader_ = nullptr;
  fdds::DataReader* arm_reader_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  std::unique_ptr<dds::StatusWatch> status_watch_;
  fdds::DataWriter* command_writer_ = nullptr;
  WriterGuid own_writer_{};          // command_writer_'s GUID: this process's claim
  WriterGuid last_foreign_owner_{};  // the last other owner a state named (said once)
  bool waiting_for_owner_ = false;   // the newest state named another owner (listener's lock)
  std::chrono::steady_clock::time_point last_claim_{};  // READY said (again)
  fdds::DataWriter* checkpoint_writer_ = nullptr;
  fdds::DataReader* store_reader_ = nullptr;
  msg::PlantState plant_state_;
  msg::JointState state_;
  std::chrono::steady_clock::time_point last_state_;  // the newest state of this joint taken
};

}  // namespace

int run_controller_node(const ControllerNodeOptions& options) {
  const std::string name = "controller-" + std::to_string(options.joint);
  dds::LoopListener listener;   // outlives the participant's readers (loop_listener.h)
  dds::MatchedReaders matched;  // and its writers (matched_readers.h)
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
    ControllerRun run(participant, matched, listener, status, *received, spec, options);
    const int rc = run.run();
    status.flush(dds::exit_flush_timeout(rc));
    return rc;
  } catch (const std::exception& e) {  // a checkpoint that does not fit, DDS refusing an entity
    spdlog::error("{}: {}", name, e.what());
    status.publish(msg::PARTICIPANT_FAILED, received->sample.run_id(), 0, e.what());
    status.flush();
    return 2;
  }
}

}  // namespace armloop::controller
