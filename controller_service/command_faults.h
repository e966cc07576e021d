// This joint's scripted command faults (docs/faults.md, "Scripted faults"): the drop_commands and
// delay_commands windows of `faults.script`. The controller applies them itself, not the launcher,
// because it knows the step each command answers: the faults fall on the same steps in every run.
// Pure and deterministic: no DDS entities, no threads, no I/O, no clock, no allocation per step.
//
// It decides which commands go out when; the node writes them (CommandOutlet). Per answered step k,
// in the order written:
//   in a drop window [step, step + window_steps)    nothing (command k is lost);
//   in a delay window (the same span)               command k is held, and command k − delay_steps
//                                                   goes out if it is of the window (held earlier);
//   otherwise                                       first, for every delay window that has ended
//                                                   and was not flushed yet, its commands still
//                                                   held (its last delay_steps steps), oldest
//                                                   first; then command k.
// Overlapping windows: the first window of the script (sorted by step) that holds k decides.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "idl/armloop.h"
#include "run_contract/run_basics.h"

namespace armloop::controller {

// Where the commands CommandFaults lets through go (the node: its command writer; a test: a list).
class CommandOutlet {
 public:
  virtual void write(const msg::JointCommand& command) = 0;

 protected:
  ~CommandOutlet() = default;
};

class CommandFaults {
 public:
  // A joint applies at most this many drop/delay windows; the script's further ones are ignored.
  static constexpr std::size_t kMaxWindows = 64;

  // The drop_commands and delay_commands windows of `script` (RunBasics::fault_script, sorted by
  // step) aimed at `joint` (1-based), the first kMaxWindows of them. Delays are at most
  // contract::kMaxCommandDelaySteps (resolve_basics checks it).
  CommandFaults(const std::vector<contract::FaultSpec>& script, int joint);

  // `command` answers step k (the steps come in increasing order): writes to `outlet` what goes out
  // now, as the header says. A held command is copied into a fixed ring (no allocation); `command`
  // itself is not kept.
  void send(std::uint64_t k, const msg::JointCommand& command, CommandOutlet& outlet);

  // This joint's windows, in script order.
  const std::vector<contract::FaultSpec>& windows() const { return windows_; }

 private:
  std::vector<contract::FaultSpec> windows_;
  std::array<bool, kMaxWindows> flushed_{};  // per window: its held commands sent
  // Command s of a delay window waits in slot s % size until step s + delay_steps (or the flush):
  // delay_steps ≤ kMaxCommandDelaySteps keeps it from being overwritten before.
  std::array<msg::JointCommand, contract::kMaxCommandDelaySteps + 1> held_;
};

}  // namespace armloop::controller
