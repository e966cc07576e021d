#include "supervisor/step_progress.h"

#include <spdlog/spdlog.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>

namespace armloop::supervisor {

StepProgress::Output StepProgress::for_stderr(Output otherwise) {
  return isatty(fileno(stderr)) != 0 ? Output::kTerminal : otherwise;
}

StepProgress::StepProgress(std::uint64_t steps, Output output, std::string who)
    : steps_(steps),
      tenth_(std::max<std::uint64_t>(1, steps / 10)),
      next_(tenth_),
      output_(output),
      who_(std::move(who)) {}

void StepProgress::reached(std::uint64_t k) {
  k = std::min(k, steps_);
  while (next_ <= steps_ && k >= next_) {
    // The last tenth is the run's last step, whatever the remainder of steps / 10.
    const std::uint64_t shown = next_ + tenth_ > steps_ ? steps_ : next_;
    if (shown == steps_ && k < steps_) break;
    print(shown);
    next_ = shown == steps_ ? steps_ + 1 : next_ + tenth_;
  }
}

void StepProgress::print(std::uint64_t k) const {
  switch (output_) {
    case Output::kTerminal:
      std::fprintf(stderr, "\r[%3d%%] step %llu/%llu%s", static_cast<int>(100 * k / steps_),
                   static_cast<unsigned long long>(k), static_cast<unsigned long long>(steps_),
                   k == steps_ ? "\n" : "");
      break;
    case Output::kLog:
      spdlog::info("{}: step {}/{}", who_, k, steps_);
      break;
    case Output::kNone:
      break;
  }
}

}  // namespace armloop::supervisor
