// Progress of a long run, every tenth of its steps: on a terminal one line rewritten in place
// ("[ 40%] step 4000/10000"), else one log line per tenth (`armloop-supervisor` under a
// launcher), or nothing. The in-process runner and the recorder report through it alike.
#pragma once

#include <cstdint>
#include <string>

namespace armloop::supervisor {

class StepProgress {
 public:
  enum class Output { kTerminal, kLog, kNone };
  // kTerminal if stderr is a terminal, else `otherwise`.
  static Output for_stderr(Output otherwise);

  // `who` names the logger's lines ("supervisor").
  StepProgress(std::uint64_t steps, Output output, std::string who = "armloop");
  // Steps 0..k-1 are done: reports each tenth passed since the last call, and the last step.
  void reached(std::uint64_t k);

 private:
  void print(std::uint64_t k) const;

  std::uint64_t steps_, tenth_, next_;
  Output output_;
  std::string who_;
};

}  // namespace armloop::supervisor
