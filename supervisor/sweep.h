// `armloop sweep SPEC`: a grid of in-process runs (base scenario × payload mass × pick time, see
// idl/sweep.proto) on every core, with a progress bar; writes sweep.csv (one row per run: the grid
// point and per joint RMS, max after transient, torque TV, and the settle time after the pick)
// and sweep.png (supervisor/plot_sweep.py).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "supervisor/metrics.h"

namespace armloop::supervisor {

struct SweepPoint {
  std::string scenario_path;
  std::string scenario;    // its name
  std::string controller;  // its controller label
  double payload_kg = 0;   // of the pick (NaN: as in the scenario)
  double pick_time_s = 0;  // (NaN: as in the scenario)
  RunMetrics metrics;
};

// Loads the sweep file and lists its grid points (metrics empty). Throws ConfigError
// "file:line: reason".
std::vector<SweepPoint> load_sweep(const std::string& spec_path, std::string& name);

// Runs every point in-process on `workers` threads (0: every core); `progress(done, total)` is
// called from the calling thread. Deterministic: a point's metrics do not depend on `workers`.
void run_sweep(std::vector<SweepPoint>& points, int workers,
               const std::function<void(std::size_t, std::size_t)>& progress);

void write_sweep_csv(const std::string& path, const std::vector<SweepPoint>& points);

// The command: exit 0 done, 1 a run or a file failed, 2 a bad sweep file.
int sweep_command(const std::string& spec_path, std::string out_dir, int workers);

}  // namespace armloop::supervisor
