// The summary of a run, typed: summary.json is an armloop::summary::RunSummary (idl/summary.proto)
// printed by protobuf's JSON printer, its keys the proto field names. One function maps each
// struct of a run (metrics, faults, timing, processes, refused commands) to its message; the
// reading back checks the file against the schema for `armloop compare`.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "idl/summary.pb.h"
#include "supervisor/fault_report.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"
#include "supervisor/run_writer.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {

// --- struct -> message, each written once -------------------------------------------------------
// Non-finite numbers and absent optional ones become null in the google.protobuf.Value fields.
summary::JointSummary joint_summary(const JointMetrics& j, const std::string& controller);
summary::EventSummary event_summary(const EventMetrics& e);
summary::VerdictSummary verdict_summary(const Verdict& v);
// joints[] (with the joints' controller labels, 1-based joint i at labels[i - 1]) and events[].
void add_metrics(const RunMetrics& m, const std::vector<std::string>& labels,
                 summary::RunSummary& s);
summary::FaultSummary fault_summary(const FaultEntry& f);
summary::ProcessSummary process_summary(const ProcessInfo& p);
// The loop statistics' part of the timing; jitter_us in free runs only.
void add_loop_timing(const LoopTiming& l, bool freerun, summary::TimingSummary& t);
summary::TimingSummary timing_summary(const RunTiming& t, const std::string& mode);
// By reason name (plant::rejections_of). Throws std::logic_error for a reason the schema lacks.
summary::RejectedCommands rejected_summary(
    const std::vector<std::pair<std::string, std::uint64_t>>& rejected);
// The whole summary of a run whose record.csv has the hex SHA-256 `record_sha256`.
summary::RunSummary run_summary(const RunConfig& cfg, const std::string& mode, const RunRecord& rec,
                                const RunMetrics& metrics, const RunTiming& timing,
                                const Verdict& verdict, const std::string& record_sha256);

// --- the file -----------------------------------------------------------------------------------
// The text of summary.json: pretty-printed, every key of the schema that is not optional present
// (timing.processes only when there are processes), in the schema's order.
std::string summary_json(const summary::RunSummary& s);
// Reads summary.json's text; `path` names the file in errors. Throws InputError naming the file
// and the field when it is not JSON, lacks a key the schema requires (the optional ones may be
// absent), or has a value of the wrong type (a Value field must be a number or null). Keys the
// schema does not know are ignored; null in a double field (an older file's non-finite number)
// reads as NaN.
summary::RunSummary parse_summary(const std::string& json, const std::string& path);
// DIR/summary.json, as parse_summary; InputError if it cannot be read.
summary::RunSummary read_run_summary(const std::string& run_dir);

// Every key path of the schema, depth first in the file's order: "scenario", ..., "joints[]" (a
// list of objects), "joints[].joint", ..., "timing.latency_us.p50", ... What
// tests/supervisor/summary_keys_test.py checks the scripts' keys against.
std::vector<std::string> summary_key_paths();

// `armloop compare`'s table: each run named by `labels` (its run directory as given; "run N" when
// none), its mode, scenario, controller and verdict; per joint its metrics, per scenario event its
// settle time. One column per run, as wide as its widest cell ("-" where a run lacks the joint or
// event, or the value is null or not finite).
std::string comparison_table(const std::vector<summary::RunSummary>& runs,
                             const std::vector<std::string>& labels = {});

}  // namespace armloop::supervisor
