#include "supervisor/run_report.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace armloop::supervisor {

namespace fs = std::filesystem;

std::string python() {
  const char* env = std::getenv("ARMLOOP_PYTHON");
  return env ? env : "/usr/bin/python3";  // Debian's, which has python3-matplotlib
}

// The figure scripts sit beside this source file in the tree, or under share/armloop installed.
std::string script_path(const std::string& name) {
  for (const fs::path& dir : {fs::path(ARMLOOP_SOURCE_DIR) / "supervisor",
                              fs::path(ARMLOOP_INSTALL_DATADIR) / "armloop"}) {
    if (fs::exists(dir / name)) return (dir / name).string();
  }
  return "";
}

void draw_figures(const std::string& dir) {
  const std::string script = script_path("plot_run.py");
  if (script.empty()) {
    spdlog::warn("plot_run.py not found: figures skipped");
    return;
  }
  const std::string cmd = python() + " '" + script + "' '" + dir + "' > /dev/null";
  if (std::system(cmd.c_str()) != 0) spdlog::warn("figures could not be drawn ({})", cmd);
}

namespace {

// "0.412 s", "0 s (never left the band)", "never", "not reached (the run ended before)".
std::string settle_text(const EventMetrics& e) {
  if (e.settle_time_s) {
    return e.left_band ? std::to_string(*e.settle_time_s) + " s" : "0 s (never left the band)";
  }
  return e.left_band ? "never" : "not reached (the record ends before it)";
}

}  // namespace

void print_summary(const RunConfig& cfg, std::uint64_t recorded, const RunMetrics& m,
                   const RunTiming& t, const Verdict& verdict, const std::string& dir) {
  const std::string steps = recorded == cfg.steps
                                ? std::to_string(cfg.steps)
                                : std::to_string(recorded) + " of " + std::to_string(cfg.steps);
  std::printf("scenario %s  controller %s  %s steps  %.2f s wall  (%.0f steps/s)\n",
              cfg.name.c_str(), cfg.controller_label().c_str(), steps.c_str(), t.wall_time_s,
              t.steps_per_second);
  std::printf("%5s %11s %11s %11s %11s %11s %8s %10s %11s %11s\n", "joint", "rms [rad]",
              "max [rad]", "max>tr", "max|u|", "TV(u)", "adapt", "gain drift", "model rms",
              "persist rms");
  for (const auto& j : m.joints) {
    std::printf("%5d %11.3e %11.3e %11.3e %11.1f %11.3e %8.3f %10.3e %11s %11.3e\n", j.joint,
                j.rms_error, j.max_abs_error, j.max_abs_error_after_transient, j.max_abs_torque,
                j.torque_total_variation, j.adaptation_active_fraction, j.gain_max_rel_change,
                j.model_rms_error ? (std::ostringstream() << std::scientific << std::setprecision(3)
                                                          << *j.model_rms_error)
                                        .str()
                                        .c_str()
                                  : "-",
                j.persistence_rms_error);
  }
  for (const auto& e : m.events) {
    std::printf("event %-8s %6.3f at t = %.3f s: settle %s\n", e.kind.c_str(), e.value, e.t,
                settle_text(e).c_str());
  }
  if (t.loop) {
    const LoopTiming& l = *t.loop;
    std::printf(
        "loop: latency p50 %.0f us  p99 %.0f us  max %.0f us;  period %.1f +- %.1f us (max "
        "%.0f);  missed deadlines %llu;  soft timeouts %llu\n",
        l.latency_p50_us, l.latency_p99_us, l.latency_max_us, l.period_mean_us, l.period_stddev_us,
        l.period_max_us, static_cast<unsigned long long>(l.missed_deadlines),
        static_cast<unsigned long long>(l.soft_timeouts));
  }
  std::printf("run directory: %s\n", dir.c_str());
  std::printf("verdict: %s (exit %d)\n", verdict_name(verdict.status),
              verdict_exit_code(verdict.status));
  for (const std::string& p : verdict.problems) std::printf("  - %s\n", p.c_str());
  for (const std::string& a : verdict.allowed) std::printf("  allowed: %s\n", a.c_str());
  for (const ExpectationCheck& c : verdict.expectations) {
    if (c.met) std::printf("  met: %s\n", c.describe().c_str());
  }
}

}  // namespace armloop::supervisor
