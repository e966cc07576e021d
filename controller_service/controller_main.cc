// armloop-controller --joint N: the controller of one joint as a DDS participant. Waits for the
// supervisor's scenario, builds its joint's controller from it and answers every plant state.
// Exit codes: 0 the run completed, 1 it failed, 2 a bad scenario, joint or checkpoint.
#include <spdlog/spdlog.h>

#include <exception>

#include "common/cli.h"
#include "common/errors.h"
#include "common/stop_signal.h"
#include "controller_service/controller_node.h"

int main(int argc, char** argv) {
  using namespace armloop;
  CLI::App app{"armloop-controller: the controller of one joint of an armloop run, over DDS",
               "armloop-controller"};
  std::string log_level = "info";
  cli::add_common_flags(app, ARMLOOP_VERSION, log_level);
  controller::ControllerNodeOptions o;
  app.add_option("--joint", o.joint, "The joint this process controls (1..n)")
      ->required()
      ->check(CLI::Range(1, 16));
  cli::add_dds_flags(app, o.domain, o.profile);
  cli::RealtimeOptions rt;
  cli::add_realtime_flags(app, rt);
  cli::add_timeout_s(app, "--scenario-timeout-s", o.scenario_timeout,
                     "How long to wait for the scenario");
  cli::add_timeout_s(app, "--ready-timeout-s", o.ready_timeout,
                     "How long to wait for the plant to match");
  cli::add_timeout_s(app, "--idle-timeout-s", o.idle_timeout,
                     "Give up when no plant state arrives for this long");
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  return cli::run_service("armloop-controller", rt,
                          [&] { return controller::run_controller_node(o); });
}
