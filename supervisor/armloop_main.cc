// armloop: the bench's launcher and tools (`armloop --help`, `armloop COMMAND --help`).
//   armloop run SCENARIO [--mode lockstep|freerun|inprocess] [--out DIR]   run a scenario, write
//               [--domain ID] [--profile NAME]                           its run directory
//   armloop compare RUN... [--plot FILE]     metrics of several runs side by side
//   armloop diff RUN_A RUN_B                 identical records, or the first difference, and
//                                            both verdicts
//   armloop sweep SPEC                       a grid of in-process runs on all cores
//   armloop gains SCENARIO                   the PID gains' stability on the arm, the joints'
//                                            inertias, and scans of ω (docs/method.md)
//   armloop recover RUN                      the summary of a run whose supervisor was killed
//                                            (verdict interrupted)
//   armloop echo TOPIC [--joint J]           the samples of one topic of a running bench
//   armloop top [--once]                     a live view of a running bench (reads only)
// Exit codes of `run` (the run's verdict, docs/faults.md): 0 ok, 1 degraded, failed expectations,
// failed or interrupted, 3 diverged, 2 bad flags or a bad scenario file (nothing was run); an
// unknown command exits 2, naming it and the commands there are.
#include <spdlog/spdlog.h>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/cli.h"
#include "common/errors.h"
#include "common/stop_signal.h"
#include "controller_service/controller_setup.h"
#include "controller_service/neuro_pid.h"
#include "run_contract/scenario_file.h"
#include "supervisor/gain_check.h"
#include "supervisor/inprocess_run.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/launcher.h"
#include "supervisor/metrics.h"
#include "supervisor/monitor.h"
#include "supervisor/record_diff.h"
#include "supervisor/run_config.h"
#include "supervisor/run_finish.h"
#include "supervisor/run_recover.h"
#include "supervisor/run_report.h"
#include "supervisor/run_summary.h"
#include "supervisor/run_writer.h"
#include "supervisor/step_progress.h"
#include "supervisor/sweep.h"

namespace {

namespace fs = std::filesystem;
using namespace armloop;

int run_command(const std::string& scenario_path, std::string out_dir, bool figures,
                std::optional<std::uint64_t> seed, bool probe) {
  supervisor::RunConfig cfg;
  try {
    cfg = supervisor::load_scenario(scenario_path, seed);
  } catch (const ConfigError& e) {
    std::cerr << "armloop run: " << e.what() << "\n";
    return cli::kExitUsage;
  }
  if (out_dir.empty()) out_dir = "runs/" + cfg.name;
  try {
    supervisor::check_run_dir(out_dir);
  } catch (const InputError& e) {
    std::cerr << "armloop run: --out: " << e.what() << "\n";
    return cli::kExitUsage;
  }

  supervisor::ControllerSet controllers;
  try {
    controllers = controller::build_controllers(cfg, cfg.controllers);
  } catch (const ConfigError& e) {
    std::cerr << "armloop run: " << e.what() << "\n";  // it names the scenario's line
    return cli::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "armloop run: " << scenario_path << ": " << e.what() << "\n";
    return cli::kExitUsage;
  }

  supervisor::StepProgress progress(
      cfg.steps, supervisor::StepProgress::for_stderr(supervisor::StepProgress::Output::kNone));
  supervisor::InProcessRunOptions options;
  options.scenario_path = scenario_path;
  options.out_dir = out_dir;
  options.figures = figures;
  options.probe = probe;
  options.print_summary = true;
  options.progress = [&](std::uint64_t k) { progress.reached(k); };
  options.loop_done = [&](std::uint64_t) { progress.reached(cfg.steps); };
  try {
    const supervisor::InProcessRun run =
        supervisor::run_scenario_inprocess(cfg, controllers, options);
    return supervisor::verdict_exit_code(run.verdict.status);
  } catch (const InputError& e) {
    std::cerr << "armloop run: " << e.what() << "\n";
    return cli::kExitFailure;
  }
}

int compare_command(const std::vector<std::string>& runs, const std::string& plot) {
  std::vector<summary::RunSummary> summaries;
  try {
    for (const auto& r : runs) summaries.push_back(supervisor::read_run_summary(r));
  } catch (const InputError& e) {
    std::cerr << "armloop compare: " << e.what() << "\n";
    return cli::kExitUsage;
  }
  std::fputs(supervisor::comparison_table(summaries, runs).c_str(), stdout);
  if (!plot.empty()) {
    const std::string script = supervisor::script_path("compare_runs.py");
    std::string cmd = supervisor::python() + " '" + script + "' '" + plot + "'";
    for (const auto& r : runs) cmd += " '" + r + "'";
    if (script.empty() || std::system((cmd + " > /dev/null").c_str()) != 0) {
      spdlog::warn("overlay plot could not be drawn");
    } else {
      std::printf("overlay: %s\n", plot.c_str());
    }
  }
  return cli::kExitOk;
}

// armloop diff A B: 0 identical records, 1 they differ, 2 a run directory cannot be read.
int diff_command(const std::string& a, const std::string& b) {
  supervisor::RecordDiff d;
  try {
    d = supervisor::diff_records(a + "/record.csv", b + "/record.csv");
  } catch (const InputError& e) {
    std::cerr << "armloop diff: " << e.what() << "\n";
    return cli::kExitUsage;
  }
  if (d.identical) {
    std::printf("identical: %llu steps, byte for byte\n",
                static_cast<unsigned long long>(d.rows_a));
  } else {
    if (!d.same_columns) std::printf("the columns differ (record.csv headers)\n");
    if (d.rows_a != d.rows_b) {
      std::printf("steps: %llu vs %llu\n", static_cast<unsigned long long>(d.rows_a),
                  static_cast<unsigned long long>(d.rows_b));
    }
    if (!d.column.empty()) {
      std::printf("first difference at step %lld, column %s: %s vs %s\n",
                  static_cast<long long>(d.first_row), d.column.c_str(), d.value_a.c_str(),
                  d.value_b.c_str());
    }
    std::printf("%llu of %llu common steps differ\n",
                static_cast<unsigned long long>(d.differing_rows),
                static_cast<unsigned long long>(std::min(d.rows_a, d.rows_b)));
  }
  std::printf("\n");
  if (compare_command({a, b}, "") != cli::kExitOk) return cli::kExitUsage;
  return d.identical ? cli::kExitOk : cli::kExitFailure;
}

// armloop recover DIR: the verdict's exit code (1: interrupted, 3 diverged), 2 if DIR cannot be
// recovered (not a run directory, a corrupted record, a summary already there).
int recover_command(const std::string& dir) {
  supervisor::Recovered r;
  try {
    r = supervisor::recover_run(dir);
  } catch (const InputError& e) {
    std::cerr << "armloop recover: " << e.what() << "\n";
    return cli::kExitUsage;
  }
  std::printf(
      "recovered %llu of %llu steps (the record ends at step %llu%s): %s/summary.json\n",
      static_cast<unsigned long long>(r.steps), static_cast<unsigned long long>(r.steps_expected),
      static_cast<unsigned long long>(r.stopped_at),
      r.bytes_truncated > 0
          ? (", " + std::to_string(r.bytes_truncated) + " bytes of a cut-short entry left out")
                .c_str()
          : "",
      dir.c_str());
  return supervisor::verdict_exit_code(r.verdict.status);
}

// armloop gains SCENARIO: what the load-time gain check sees, and scans of ω over designs.
// --sample-period-s, when given, replaces the scenario's gain_check.sample_period_s.
int gains_command(const std::string& path, std::optional<double> period_flag, bool scan) {
  try {
    const supervisor::RunConfig cfg = supervisor::parse_scenario(
        contract::read_scenario_text(path), path, std::nullopt,
        [](scenario::Scenario& s) { s.mutable_gain_check()->set_on_unstable("off"); });
    const double period = period_flag.value_or(cfg.gain_sample_period_s);
    const supervisor::GainCheckReport report = supervisor::check_gains(cfg, period);
    std::vector<supervisor::GainScan> scans;
    if (scan) {
      const std::vector<double> scales{0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0,
                                       1.5,  2.0, 3.0, 4.0, 6.0, 8.0};
      for (const auto from :
           {supervisor::DesignInertia::kAsGiven, supervisor::DesignInertia::kDiagonalMax,
            supervisor::DesignInertia::kEffectiveMin, supervisor::DesignInertia::kEffectiveMax,
            supervisor::DesignInertia::kEffectiveMaxGravity, supervisor::DesignInertia::kRobust}) {
        scans.push_back(supervisor::scan_gains(cfg, report, period, from, scales));
      }
    }
    std::fputs(supervisor::format_gain_report(cfg, report, scans).c_str(), stdout);
    return report.stable() ? cli::kExitOk : cli::kExitFailure;
  } catch (const ConfigError& e) {
    std::cerr << "armloop gains: " << e.what() << "\n";
    return cli::kExitUsage;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"armloop: a DDS controller-in-the-loop bench for robot manipulators", "armloop"};
  std::string log_level = "warn";
  cli::add_common_flags(app, ARMLOOP_VERSION, log_level);
  app.require_subcommand(1);
  app.fallthrough();  // --log-level may also follow the subcommand

  auto* run = app.add_subcommand("run", "Run a scenario and write its run directory");
  run->footer(
      "Exit code: the run's verdict (summary.json verdict; docs/faults.md): 0 ok, 1 degraded, "
      "failed_expectations, failed or interrupted, 3 diverged (a state out of bounds stopped "
      "the run), 2 bad flags or input (nothing started).");
  std::string scenario, mode = "lockstep", out, profile = "default";
  bool no_figures = false, no_probe = false;
  int domain = 0;
  run->add_option("SCENARIO", scenario, "Scenario file (protobuf text format)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--mode", mode,
                  "lockstep or freerun: plant, controllers and supervisor as separate processes "
                  "over DDS; inprocess: the reference loop in this process")
      ->check(CLI::IsMember({"inprocess", "lockstep", "freerun"}))
      ->capture_default_str();
  run->add_option("--out", out, "Run directory (default runs/<scenario name>)");
  run->add_flag("--no-figures", no_figures, "Do not draw the figures");
  // lockstep / freerun: the plant and the controllers run SCHED_FIFO with memory locked.
  cli::RealtimeOptions realtime;
  cli::add_realtime_flags(*run, realtime);
  std::optional<std::uint64_t> seed;
  cli::add_seed_flag(*run, seed,
                     "Replace the scenario's seed (initial weights, measurement noise)");
  cli::add_dds_flags(*run, domain, profile);  // distributed modes
  run->add_flag("--no-sensitivity-probe", no_probe,
                "inprocess: skip the analysis-only finite difference of the plant (then no "
                "sensitivity.csv and no jacobian_sign_agreement; record.csv is the same)");

  auto* compare = app.add_subcommand("compare", "Compare the metrics of run directories");
  std::vector<std::string> runs;
  std::string plot;
  compare->add_option("RUN", runs, "Run directories")->required();
  compare->add_option("--plot", plot, "Write an overlay plot of the tracking errors here");

  auto* diff = app.add_subcommand(
      "diff", "Compare two run directories: identical records, or where they first differ");
  std::string diff_a, diff_b;
  diff->add_option("RUN_A", diff_a, "Run directory")->required()->check(CLI::ExistingDirectory);
  diff->add_option("RUN_B", diff_b, "Run directory")->required()->check(CLI::ExistingDirectory);

  auto* sweep = app.add_subcommand(
      "sweep", "Run a grid of in-process scenarios on all cores; write sweep.csv and sweep.png");
  std::string sweep_spec, sweep_out;
  int sweep_workers = 0;
  sweep->add_option("SPEC", sweep_spec, "Sweep file (protobuf text format, idl/sweep.proto)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep->add_option("--out", sweep_out, "Output directory (default runs/sweep-<name>)");
  sweep->add_option("--workers", sweep_workers, "Worker threads (default: every core)")
      ->check(CLI::NonNegativeNumber);

  auto* recover = app.add_subcommand(
      "recover",
      "Write the summary of a run whose supervisor was killed, from its streamed record.pb "
      "(verdict interrupted)");
  recover->footer(
      "Exit code: the verdict's (1 interrupted, 3 diverged); 2 if RUN is not a run directory, its "
      "record is corrupt, or it has its summary.json already.");
  std::string recover_dir;
  recover->add_option("RUN", recover_dir, "Run directory")->required();

  auto* gains = app.add_subcommand(
      "gains", "The PID gains' discrete-time stability on the scenario's arm, and its inertias");
  gains->footer(
      "Exit code: 0 stable, 1 unstable (a run would be refused), 2 a bad scenario. The check "
      "linearizes the arm along the reference (docs/method.md, \"Gains and the arm's effective "
      "inertia\").");
  std::string gains_file;
  std::optional<double> gains_period;
  bool gains_scan = false;
  gains->add_option("SCENARIO", gains_file, "Scenario file")->required()->check(CLI::ExistingFile);
  gains
      ->add_option("--sample-period-s", gains_period,
                   "Linearize the reference this often (default: the scenario's "
                   "gain_check.sample_period_s, 0.1 s unless it says)")
      ->check(CLI::Range(0.001, 10.0));
  gains->add_flag("--scan", gains_scan,
                  "Also scan the triple-pole design over scales of ω on each inertia");

  supervisor::MonitorOptions mon;
  std::string echo_topic;
  auto* echo = app.add_subcommand("echo", "Print the samples of one topic of a running bench");
  echo->add_option("TOPIC", echo_topic,
                   "plant_state, joint_state, joint_command, status, events, "
                   "loop_statistics, scenario, checkpoint")
      ->required();
  echo->add_option("--joint", mon.joint, "Only this joint (keyed topics)")
      ->check(CLI::Range(1, 16));
  echo->add_option("--count", mon.count, "Stop after this many samples (exit 1 if fewer came)")
      ->check(CLI::PositiveNumber);
  echo->add_option("--duration-s", mon.duration_s, "Stop after this long")
      ->check(CLI::PositiveNumber);
  auto* top = app.add_subcommand("top", "Live view of a running bench (reads only)");
  top->add_flag("--once", mon.once,
                "Print one snapshot and exit (exit 1, saying so, when no bench is on the domain)");
  top->add_option("--duration-s", mon.duration_s, "--once: observe this long (default 1.5 s)")
      ->check(CLI::PositiveNumber);
  for (auto* sub : {echo, top}) cli::add_dds_flags(*sub, mon.domain, mon.profile);

  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  if (*echo || *top) {
    install_stop_handlers();
    try {
      return *echo ? supervisor::echo_command(echo_topic, mon) : supervisor::top_command(mon);
    } catch (const ConfigError& e) {
      std::cerr << "armloop " << (*echo ? "echo" : "top") << ": " << e.what() << "\n";
      return cli::kExitUsage;
    }
  }
  if (*diff) return diff_command(diff_a, diff_b);
  if (*recover) return recover_command(recover_dir);
  if (*gains) return gains_command(gains_file, gains_period, gains_scan);
  if (*sweep) return supervisor::sweep_command(sweep_spec, sweep_out, sweep_workers);
  if (*run && mode != "inprocess") {
    if (!out.empty()) {  // before any process starts (the default, runs/<name>: the supervisor's)
      try {
        supervisor::check_run_dir(out);
      } catch (const InputError& e) {
        std::cerr << "armloop run: --out: " << e.what() << "\n";
        return cli::kExitUsage;
      }
    }
    install_stop_handlers();
    supervisor::LaunchOptions o;
    o.scenario_path = scenario;
    o.mode = mode;
    o.out_dir = out;
    o.seed = seed;
    o.domain = domain;
    o.profile = profile;
    o.log_level = log_level;
    o.figures = !no_figures;
    o.realtime = realtime;
    return supervisor::launch_distributed(o);
  }
  if (*run) return run_command(scenario, out, !no_figures, seed, !no_probe);
  return compare_command(runs, plot);
}
