// The plant's side of a run, pure: the arm and its sensor, the command gate, safe hold, the
// lockstep barrier, the payload events and the loop's statistics, stepped in the order the sync
// contract fixes (docs/architecture.md, "The sync contract"). No DDS entities, no threads, no I/O,
// no logging: the plant node (plant_node.cc) takes the samples from its readers, hands each here,
// writes what this fills, and logs what it reports. Everything on the per-step path is sized
// once, in the constructor: no allocation per step.
//
// Per step k: apply_events(k) -> measure() -> fill_joint_state / fill_state (state k out) ->
// offer() every command taken -> (lockstep: barrier().complete()) -> advance(k) -> divergence(k +
// 1) (out of bounds: the run stops, with state k + 1 the last one out).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/joint_vector.h"
#include "common/writer_guid.h"
#include "idl/armloop.h"
#include "plant_service/command_gate.h"
#include "plant_service/divergence.h"
#include "plant_service/lockstep_barrier.h"
#include "plant_service/loop_statistics.h"
#include "plant_service/plant.h"
#include "plant_service/plant_config.h"
#include "plant_service/safe_hold.h"
#include "plant_service/sensor.h"
#include "run_contract/run_basics.h"

namespace armloop::plant {

// How the lockstep clock is set for a run: the node's flags, unless the scenario sets the loss
// timeout (faults.lockstep_timeout_s).
LockstepBarrierParams lockstep_clock(int joints, std::chrono::milliseconds soft_timeout,
                                     std::chrono::milliseconds hard_timeout,
                                     const PlantConfig& own);

class PlantLoop {
 public:
  using Clock = std::chrono::steady_clock;

  // A payload event due at a step that has passed (applied at once), or refused by the plant.
  struct EventNote {
    std::uint64_t event_id = 0, due_step = 0;
    double payload_kg = 0;
    bool late = false, refused = false;
  };

  PlantLoop(const contract::RunBasics& run, const PlantConfig& own, std::uint64_t run_id,
            bool freerun, const LockstepBarrierParams& clock);

  // A payload event (ScenarioEvent EVENT_PAYLOAD_MASS of this run): kept until its step.
  void schedule_payload(std::uint64_t event_id, std::uint64_t step, double kg);
  // The ownership handshake's decision (ScenarioEvent EVENT_JOINT_OWNER, docs/faults.md): from
  // now on joint i (0-based) takes commands from `writer` only, and its JointState names it.
  // Returns true if the joint is lost (the caller lets a lockstep barrier wait for it again).
  bool assign_owner(int i, const WriterGuid& writer);
  // Joint i's owner (0-based; null before the handshake names one).
  const WriterGuid& owner(int i) const { return owners_[static_cast<std::size_t>(i)]; }
  // Applies the payload events due at step k, late ones at once; `note(const EventNote&)` is
  // called for each late or refused one (the node warns).
  template <typename Note>
  void apply_events(std::uint64_t k, Note&& note);

  // The sensor's reading of the arm's state now (what state k carries to the controllers).
  void measure();
  // JointState of joint i (0-based) at step k, and PlantState k (torque, masks and last command
  // steps as of the step before: state k reports the torque applied over step k - 1).
  void fill_joint_state(int i, std::uint64_t k, msg::JointState& out) const;
  void fill_state(std::uint64_t k, msg::PlantState& out) const;

  // A command taken from joint `channel`'s partition (1-based) while the plant is at step k,
  // `writer` the id of the writer that sent it, `latency_us` state k out -> command in. Passes
  // the gate (command_gate.h); an accepted one sets the joint's torque in safe hold (freerun: the
  // newest wins) and, if it is for step k, counts as the joint's answer (lockstep barrier,
  // latency statistics). Returns the gate's verdict.
  Rejection offer(const msg::JointCommand& c, std::uint64_t writer, std::uint64_t k, int channel,
                  double latency_us);

  // Safe hold and the RK4 step over [t_k, t_k+1). Returns the joints whose mode changed
  // (SafeHold::mode). A lost joint stays its owner's until the handshake names another.
  std::uint32_t advance(std::uint64_t k);
  // The arm's state now (state k, after advance(k − 1)) out of the divergence bounds: the run
  // must stop at once (docs/faults.md, "Verdicts").
  std::optional<Divergence> divergence(std::uint64_t k) const;

  // LoopStatistics of the window (or the whole run: participant "plant-run"), with the gate's
  // refusals by reason.
  msg::LoopStatistics statistics(bool whole_run);

  const Plant& plant() const { return plant_; }
  SafeHold& hold() { return hold_; }
  const SafeHold& hold() const { return hold_; }
  LockstepBarrier& barrier() { return barrier_; }
  LoopStatisticsAccumulator& stats() { return stats_; }
  const CommandGate& gate() const { return gate_; }
  int joint_count() const { return n_; }

 private:
  struct Pending {
    std::uint64_t event_id, step;
    double kg;
  };

  double dt_;  // [s]
  std::uint64_t run_id_;
  bool freerun_;
  int n_;
  Plant plant_;
  Sensor sensor_;
  SafeHold hold_;
  LockstepBarrier barrier_;
  LoopStatisticsAccumulator stats_;
  CommandGate gate_;
  std::vector<Pending> pending_;                 // in arrival order
  std::array<WriterGuid, kMaxJoints> owners_{};  // each joint's owner, as its JointState names it
  JointVector q_meas_, qdot_meas_, tau_;
  DivergenceBounds divergence_bounds_;
};

template <typename Note>
void PlantLoop::apply_events(std::uint64_t k, Note&& note) {
  if (pending_.empty()) return;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->step > k) {
      ++it;
      continue;
    }
    const bool late = it->step < k;
    const bool refused = !plant_.set_payload(it->kg);
    if (late || refused) note(EventNote{it->event_id, it->step, it->kg, late, refused});
    it = pending_.erase(it);
  }
}

}  // namespace armloop::plant
