#include "controller_service/command_faults.h"

namespace armloop::controller {

namespace {

using Kind = contract::FaultSpec::Kind;

}  // namespace

CommandFaults::CommandFaults(const std::vector<contract::FaultSpec>& script, int joint) {
  for (const contract::FaultSpec& f : script) {
    if (f.joint == joint && (f.kind == Kind::kDropCommands || f.kind == Kind::kDelayCommands)) {
      if (windows_.size() < kMaxWindows) windows_.push_back(f);
    }
  }
}

void CommandFaults::send(std::uint64_t k, const msg::JointCommand& command, CommandOutlet& outlet) {
  for (const contract::FaultSpec& w : windows_) {
    if (k < w.step || k >= w.step + w.window_steps) continue;
    if (w.kind == Kind::kDropCommands) return;
    held_[k % held_.size()] = command;  // sent when step k + delay_steps is answered
    if (k >= w.step + w.delay_steps) outlet.write(held_[(k - w.delay_steps) % held_.size()]);
    return;
  }
  // Past a delay window: what it still holds goes out now, oldest first.
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    const contract::FaultSpec& w = windows_[i];
    const std::uint64_t end = w.step + w.window_steps;
    if (w.kind != Kind::kDelayCommands || flushed_[i] || k < end) continue;
    flushed_[i] = true;
    for (std::uint64_t s = end > w.delay_steps ? end - w.delay_steps : 0; s < end; ++s) {
      if (s >= w.step) outlet.write(held_[s % held_.size()]);
    }
  }
  outlet.write(command);
}

}  // namespace armloop::controller
