// Writes a run directory: record.csv, record.pb, events.csv, summary.json (docs/interfaces.md).
#pragma once

#include <string>

#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

struct RunTiming {
  double wall_time_s = 0;
  double steps_per_second = 0;
};

// The CSV header for n joints (t; per joint q, qdot, qd, qhat, u, k1..k3, adapt, qmeas, qdotmeas,
// em, eu, sens_model, sens_true; payload_kg).
std::string record_csv_header(int joint_count);

// Writes every file into `dir` (created if needed). Returns the SHA-256 of record.csv, which
// summary.json also carries. Throws InputError naming the file on I/O failure.
std::string write_run(const std::string& dir, const RunConfig& cfg, const std::string& mode,
                      const RunRecord& record, const RunMetrics& metrics, const RunTiming& timing);

// Hex SHA-256 of a file's bytes (OpenSSL). Throws InputError if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace armloop::supervisor
