// What an operator sees at the end of a run: the summary table on stdout and the figures of the
// run directory (supervisor/plot_run.py; skipped with a warning without matplotlib).
#pragma once

#include <cstdint>
#include <string>

#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_writer.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {

// The steps recorded (of the scenario's), the metrics table, each event's settle time, the loop's
// timing, and the verdict last, with every problem, allowance and met expectation on a line of
// its own.
void print_summary(const RunConfig& cfg, std::uint64_t recorded, const RunMetrics& metrics,
                   const RunTiming& timing, const Verdict& verdict, const std::string& dir);
void draw_figures(const std::string& dir);
// The path of a shipped helper script (plot_run.py, ...), in the source tree or installed; "" if
// not found.
std::string script_path(const std::string& name);
// The Python that runs them: $ARMLOOP_PYTHON, else /usr/bin/python3.
std::string python();

}  // namespace armloop::supervisor
