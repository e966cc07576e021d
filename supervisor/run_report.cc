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

void print_summary(const RunConfig& cfg, const RunMetrics& m, const RunTiming& t,
                   const std::string& dir) {
  std::printf("scenario %s  controller %s  %llu steps  %.2f s wall  (%.0f steps/s)\n",
              cfg.name.c_str(), cfg.controller_label().c_str(),
              static_cast<unsigned long long>(cfg.steps), t.wall_time_s, t.steps_per_second);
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
                e.settle_time_s ? (std::to_string(*e.settle_time_s) + " s").c_str() : "never");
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
}

}  // namespace armloop::supervisor
