// A whole in-process run of a resolved scenario, as `armloop run --mode inprocess` and the Python
// API (`armloop.run`) make it, written once so that both make the same record: the controllers
// built from the scenario, the reference loop (inprocess_runner.h), the metrics and the verdict,
// and, when a run directory is given, the directory with each joint's learned weights.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "controller_service/controller_setup.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"
#include "supervisor/run_timing.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {

struct InProcessRunOptions {
  std::string scenario_path;   // names the scenario in warnings (its name when empty)
  std::string out_dir;         // the run directory to write; empty: nothing is written
  bool figures = false;        // draw the figures into out_dir (plot_run.py)
  bool probe = true;           // the analysis-only finite difference (sensitivity.csv)
  bool print_summary = false;  // the CLI's summary on stdout
  // Called every 10 % of the steps (may be empty); it may throw to abandon the run (nothing is
  // written then).
  std::function<void(std::uint64_t step)> progress;
  // Called once the loop has ended, before anything is written (may be empty): the CLI ends its
  // progress line there, before the summary.
  std::function<void(std::uint64_t steps_recorded)> loop_done;
};

struct InProcessRun {
  RunRecord record;
  RunTiming timing;
  Verdict verdict;
  std::string summary_json;  // summary.json's text (record_sha256 empty when nothing is written)
};

// Runs `controllers` (build_controllers(cfg, cfg.controllers): the caller builds them, so that a
// scenario whose controllers cannot be built is refused before anything runs). Throws InputError
// naming a file of out_dir that cannot be written; the caller checks out_dir first
// (check_run_dir) so that no run computes for nothing.
InProcessRun run_scenario_inprocess(const RunConfig& cfg, controller::ControllerSet& controllers,
                                    const InProcessRunOptions& options);

}  // namespace armloop::supervisor
