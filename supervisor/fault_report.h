// What a run's faults did, from its record (docs/faults.md): each loss of a joint's controller
// with the step it was detected, how many periods after the joint's newest command, when the
// controller came back and took over, and the largest torque step during the hand-over. Pure:
// computed from the RunRecord's fault events (joint_lost, handover, joint_live) and its torques.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "supervisor/run_config.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

struct FaultEntry {
  int joint = 0;                        // 1-based
  std::uint64_t lost_step = 0;          // first step with the fallback torque
  std::uint64_t last_command_step = 0;  // the step the newest applied command answered
  std::optional<std::uint64_t> handover_step, live_step;
  // |u(h) − u(h−1)| at the hand-over's first step h [N·m]; none when either step is not in the
  // record (or not back).
  std::optional<double> handover_jump;
  bool scripted = false;  // a scripted fault of this joint came at or before the loss
  std::uint64_t detect_periods() const { return lost_step - last_command_step; }
};

std::vector<FaultEntry> fault_entries(const RunConfig& cfg, const RunRecord& rec);

}  // namespace armloop::supervisor
