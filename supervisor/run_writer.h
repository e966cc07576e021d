// Writes a run directory: record.csv, record.pb, events.csv, summary.json (docs/interfaces.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"
#include "supervisor/run_timing.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {

// The CSV header for n joints (t; per joint q, qdot, qd, qhat, u, k1..k3, adapt, qmeas, qdotmeas,
// em, eu, sens_model, sens_true; payload_kg).
std::string record_csv_header(int joint_count);

// Writes every file into `dir` (created if needed); summary.json is run_summary()'s
// (supervisor/run_summary.h). Returns the SHA-256 of record.csv, which summary.json also carries.
// Throws InputError naming the file on I/O failure.
std::string write_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                      const RunRecord& record, const RunMetrics& metrics, const RunTiming& timing,
                      const Verdict& verdict);

// Proves that the run directory `dir` can be created and written (the folders it lacks made, a
// probe file written, and both removed again), before a run starts: a run must not compute for
// minutes to find it cannot keep its record. Throws InputError naming the directory and why.
void check_run_dir(const std::string& dir);

// Hex SHA-256 of a file's bytes (OpenSSL). Throws InputError if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace armloop::supervisor
