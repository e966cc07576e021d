// Writes a run directory: record.csv, record.pb, events.csv, columns.json, summary.json, and
// sensitivity.csv in-process (docs/interfaces.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "supervisor/metrics.h"
#include "supervisor/record_stream.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"
#include "supervisor/run_timing.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {

// The CSV header for n joints (t; per joint q, qdot, qd, qhat, u, k1..k3, adapt, qmeas, qdotmeas,
// em, eu, sens_model; payload_kg): what every mode records, so that an in-process and a
// distributed record.csv of one scenario can be equal byte for byte.
std::string record_csv_header(int joint_count);
// The number of record.csv's columns for n joints, and one row's values in the header's order
// (adapt as 0 or 1): what record.csv prints and the Python API hands out as arrays.
std::size_t record_row_width(int joint_count);
// Appends v as record.csv prints every number: what printf's %.17g prints (doubles round-trip).
void append_csv_number(std::string& line, double v);
void record_row_values(const StepRow& step, const JointRow* joints, int joint_count, double* out);
// sensitivity.csv's header (t; sens_true per joint): the in-process analysis probe, the plant's
// ∂q(k+1)/∂u(k), which needs a copy of the plant and so exists in-process only.
std::string sensitivity_csv_header(int joint_count);
// columns.json beside record.csv: {"files": [{"file": "record.csv: ...", "columns": [{"name",
// "unit", "meaning", "joint"}, ...]}, and sensitivity.csv's table when `with_sensitivity`]}, each
// in its header's order, so that a reader of the CSV has the units and sign conventions without
// the docs. Throws InputError if the JSON printer refuses.
std::string record_columns_json(int joint_count, bool with_sensitivity = false);

// The record header's fields of a run (the scenario's text, path and seed are the caller's).
RecordInfo record_info(const RunConfig& cfg, const std::string& mode,
                       const std::vector<std::string>& labels);

enum class RecordFiles {
  kWriteAll,  // write record.csv and record.pb from the RunRecord
  kStreamed,  // they are there (stream_run_record): events.csv and summary.json only
};

// A run's record made from its streamed record.pb (docs/faults.md, "Durable records").
struct StreamedRecord {
  RecordFile file;  // file.record: no rows but those the fault report reads (streamed_steps)
  RunMetrics metrics;
};

// Reads DIR/record.pb twice, never holding its rows: the events and the footer first, then row
// by row record.csv and the metrics. Throws InputError naming the file.
StreamedRecord stream_run_record(const std::string& dir, const RunConfig& cfg);

// Writes every file into `dir` (created if needed), record.csv and record.pb as `files` says;
// summary.json is run_summary()'s (supervisor/run_summary.h).
// Returns the SHA-256 of record.csv, which summary.json also carries. Throws InputError naming
// the file on I/O failure.
std::string write_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                      const RunRecord& record, const RunMetrics& metrics, const RunTiming& timing,
                      const Verdict& verdict, RecordFiles files = RecordFiles::kWriteAll);

// Proves that the run directory `dir` can be created and written (the folders it lacks made, a
// probe file written, and both removed again), before a run starts: a run must not compute for
// minutes to find it cannot keep its record. Throws InputError naming the directory and why, also
// when it holds an interrupted run (holds_interrupted_run): `armloop recover` first.
void check_run_dir(const std::string& dir);

// `dir` has a record.pb and no summary.json: a run whose supervisor was killed (or is running).
bool holds_interrupted_run(const std::string& dir);

// Hex SHA-256 of a file's bytes (OpenSSL). Throws InputError if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace armloop::supervisor
