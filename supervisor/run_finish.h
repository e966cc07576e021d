// The end of every run, in-process (`armloop run --mode inprocess`) or distributed
// (armloop-supervisor), written once: the metrics from the record, the run directory, each
// joint's learned weights, the figures, the summary on stdout; and what the faults did.
#pragma once

#include <functional>
#include <string>

#include "idl/armloop.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"
#include "supervisor/run_writer.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {

// Computes the metrics and the verdict (verdict.h; `end`: how the run ended), writes the run
// directory `dir` (run_writer.h), calls `save_weights(dir)` (in-process: from the controllers;
// distributed: the checkpoints received), draws the figures if asked and prints the summary with
// the verdict. Returns the verdict (its exit code is the run's). Throws InputError naming a file
// that cannot be written (before the figures). `print`: the summary on stdout.
Verdict finish_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                   const RunRecord& record, const RunTiming& timing, const RunEnd& end,
                   bool figures, const std::function<void(const std::string& dir)>& save_weights,
                   bool print = true);

// The same for a record streamed to DIR/record.pb (the supervisor's; a recovered run's), which is
// read back without holding its rows (stream_run_record): `end_of` says how the run ended given
// the record read back (its steps_recorded(), divergence). Returns the verdict and the record
// (rows: only those the fault report reads). Throws InputError.
Verdict finish_streamed_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                            const RunTiming& timing,
                            const std::function<RunEnd(const RecordFile& file)>& end_of,
                            bool figures,
                            const std::function<void(const std::string& dir)>& save_weights,
                            RunRecord& record);

// Warns of each loss of a joint's controller (fault_report.h); the verdict judges them.
void report_faults(const RunConfig& cfg, const RunRecord& record);

// The plant's whole-run LoopStatistics ("plant-run") as the summary's loop timing.
LoopTiming loop_timing(const msg::LoopStatistics& s);

}  // namespace armloop::supervisor
