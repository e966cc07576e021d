#include "supervisor/inprocess_run.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "controller_service/controller_setup.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/metrics.h"
#include "supervisor/run_finish.h"
#include "supervisor/run_report.h"
#include "supervisor/run_summary.h"

namespace armloop::supervisor {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

InProcessRun run_scenario_inprocess(const RunConfig& cfg, controller::ControllerSet& controllers,
                                    const InProcessRunOptions& options) {
  if (!cfg.fault_script.empty()) {
    spdlog::warn(
        "{}: faults.script ({} faults) applies to distributed runs only (there are no "
        "processes to kill in-process): ignored",
        options.scenario_path.empty() ? "scenario " + cfg.name : options.scenario_path,
        cfg.fault_script.size());
  }
  InProcessRun run;
  InProcessOptions loop;
  loop.true_sensitivity = options.probe;
  loop.progress = options.progress;
  const auto start = std::chrono::steady_clock::now();
  run_inprocess(cfg, controllers, run.record, loop);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.timing.wall_time_s = wall;
  run.timing.steps_per_second = static_cast<double>(run.record.steps.size()) / wall;
  if (options.loop_done) options.loop_done(run.record.steps.size());

  if (options.out_dir.empty()) {
    const RunMetrics metrics = compute_metrics(cfg, run.record);
    run.verdict = judge_run(cfg, run.record, metrics, run.timing, {});
    run.summary_json = summary_json(
        run_summary(cfg, "inprocess", run.record, metrics, run.timing, run.verdict, ""));
    if (options.print_summary) {
      print_summary(cfg, run.record.steps.size(), metrics, run.timing, run.verdict, "");
    }
    return run;
  }
  const auto save_weights = [&](const std::string& dir) {
    for (int i = 0; i < cfg.joint_count(); ++i) {
      const std::string saved = controller::save_controller_weights(
          cfg.name, cfg.controllers[static_cast<std::size_t>(i)], i,
          *controllers[static_cast<std::size_t>(i)], dir);
      if (!saved.empty()) spdlog::info("joint {}: weights saved to {}", i + 1, saved);
    }
  };
  run.verdict = finish_run(options.out_dir, cfg, "inprocess", run.record, run.timing, {},
                           options.figures, save_weights, options.print_summary);
  run.summary_json = read_text(options.out_dir + "/summary.json");
  return run;
}

}  // namespace armloop::supervisor
