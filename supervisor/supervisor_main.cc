// armloop-supervisor SCENARIO: scripts a distributed run (docs/architecture.md): publishes the
// scenario, waits for the plant and every controller, starts the run, injects its events,
// records every step and writes the run directory.
// Exit codes: 0 complete, 1 failed or incomplete (the message names the process), 2 bad input.
#include <spdlog/spdlog.h>

#include <exception>

#include "common/cli.h"
#include "common/errors.h"
#include "common/stop_signal.h"
#include "supervisor/supervisor_node.h"

int main(int argc, char** argv) {
  using namespace armloop;
  CLI::App app{"armloop-supervisor: scripts and records a distributed armloop run",
               "armloop-supervisor"};
  std::string log_level = "info";
  cli::add_common_flags(app, ARMLOOP_VERSION, log_level);
  supervisor::SupervisorOptions o;
  bool no_figures = false;
  app.add_option("SCENARIO", o.scenario_path, "Scenario file (protobuf text format)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mode", o.mode, "lockstep or freerun")
      ->check(CLI::IsMember({"lockstep", "freerun"}))
      ->capture_default_str();
  app.add_option("--out", o.out_dir, "Run directory (default runs/<scenario name>)");
  cli::add_seed_flag(app, o.seed, "Replace the scenario's seed");
  cli::add_dds_flags(app, o.domain, o.profile);
  app.add_flag("--no-figures", no_figures, "Do not draw the figures");
  cli::add_timeout_s(app, "--ready-timeout-s", o.ready_timeout,
                     "How long to wait for every process to be ready");
  cli::add_timeout_s(app, "--stall-timeout-s", o.stall_timeout,
                     "Fail when no sample arrives for this long");
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  o.figures = !no_figures;
  return cli::run_service("armloop-supervisor", [&] { return supervisor::run_supervisor_node(o); });
}
