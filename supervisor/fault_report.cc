#include "supervisor/fault_report.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace armloop::supervisor {

std::vector<FaultEntry> fault_entries(const RunConfig& cfg, const RunRecord& rec) {
  std::unordered_map<std::uint64_t, std::size_t> row_of;  // step -> index in rec.steps
  for (std::size_t i = 0; i < rec.steps.size(); ++i) row_of[rec.steps[i].step] = i;
  const auto torque = [&](std::uint64_t step, int j, double& u) {
    const auto it = row_of.find(step);
    if (it == row_of.end()) return false;
    u = rec.at(it->second, j).u;
    return std::isfinite(u);
  };
  std::vector<FaultEntry> out;
  std::vector<int> open(static_cast<std::size_t>(rec.joint_count), -1);  // entry per joint
  for (const EventRow& e : rec.events) {
    if (e.joint < 1 || e.joint > rec.joint_count) continue;
    int& at = open[static_cast<std::size_t>(e.joint - 1)];
    if (e.kind == kJointLostEvent) {
      FaultEntry f;
      f.joint = e.joint;
      f.lost_step = e.step;
      f.last_command_step = static_cast<std::uint64_t>(e.value);
      f.scripted =
          std::any_of(cfg.fault_script.begin(), cfg.fault_script.end(), [&](const FaultSpec& s) {
            return s.joint == e.joint && s.step <= e.step &&
                   s.kind != FaultSpec::Kind::kCorruptCommands;
          });
      out.push_back(f);
      at = static_cast<int>(out.size()) - 1;
    } else if (at >= 0 && e.kind == kHandoverEvent) {
      out[static_cast<std::size_t>(at)].handover_step = e.step;
    } else if (at >= 0 && e.kind == kJointLiveEvent) {
      out[static_cast<std::size_t>(at)].live_step = e.step;
      at = -1;
    }
  }
  // The torque step the hand-over itself introduces: at the first ramp step (the controller's
  // own torque changes later in the ramp are its dynamics, not the switch).
  for (FaultEntry& f : out) {
    if (!f.handover_step || *f.handover_step == 0) continue;
    double a = 0, b = 0;
    if (torque(*f.handover_step - 1, f.joint - 1, a) && torque(*f.handover_step, f.joint - 1, b)) {
      f.handover_jump = std::abs(b - a);
    }
  }
  return out;
}

}  // namespace armloop::supervisor
