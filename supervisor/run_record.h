// What a run records, in memory: one row per step, one JointRow per joint and step. Filled by a
// runner (in-process here; the supervisor from DDS samples later) with storage reserved up front.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plant_service/divergence.h"

namespace armloop::supervisor {

struct JointRow {
  double q = 0, qdot = 0;            // true state at k [rad, rad/s]
  double q_meas = 0, qdot_meas = 0;  // what the controller saw
  double q_d = 0;                    // reference at k
  double q_hat = 0;                  // prediction of q(k+1) made at k (NaN: no model)
  double u = 0;                      // torque applied over [t_k, t_k+1)
  double k1 = 0, k2 = 0, k3 = 0;
  bool adapt = false;
  double e_m = 0, e_u = 0;  // model error e_m(k), virtual command error e*_u(k+1)
  double sens_model = 0;    // ∂q̂(k+1)/∂u(k)
  double sens_true = 0;     // the plant's ∂q(k+1)/∂u(k) (in-process analysis)
};

struct StepRow {
  std::uint64_t step = 0;
  double t = 0;
  double payload_kg = 0;
};

// The kinds of the record's fault events (events.csv), at the step whose torque they first shape.
inline constexpr const char* kJointLostEvent = "joint_lost";  // value: the newest command's step
inline constexpr const char* kHandoverEvent = "handover";     // the controller is back: ramp
inline constexpr const char* kJointLiveEvent = "joint_live";  // the controller's torque, whole

inline bool is_fault_event(const std::string& kind) {
  return kind == kJointLostEvent || kind == kHandoverEvent || kind == kJointLiveEvent;
}

struct EventRow {
  std::uint64_t step = 0;
  double t = 0;
  std::string kind;
  double value = 0;
  int joint = 0;
};

struct RunRecord {
  int joint_count = 0;
  std::uint64_t steps_expected = 0;
  std::vector<StepRow> steps;
  std::vector<JointRow> joints;  // steps.size() * joint_count, row-major by step
  std::vector<EventRow> events;
  std::vector<std::string> controller;  // label per joint
  std::uint64_t samples_lost = 0;
  std::vector<std::uint64_t> guard_events;  // per joint
  // Distributed runs: the commands the plant refused, by reason (empty in-process).
  std::vector<std::pair<std::string, std::uint64_t>> rejected;
  // The state that stopped the run (plant_service/divergence.h): the record ends at the step
  // before it.
  std::optional<plant::Divergence> divergence;

  // A record streamed to its file (the supervisor's, a recovered one) is not held whole: then
  // steps/joints keep only the rows the fault report reads, and this counts the record's steps.
  std::optional<std::uint64_t> streamed_steps;
  std::uint64_t steps_recorded() const { return streamed_steps ? *streamed_steps : steps.size(); }

  const JointRow& at(std::size_t step, int joint) const {
    return joints[step * static_cast<std::size_t>(joint_count) + static_cast<std::size_t>(joint)];
  }
};

}  // namespace armloop::supervisor
