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
  int scenario_s = 30, ready_s = 30, idle_s = 10;
  app.add_option("--joint", o.joint, "The joint this process controls (1..n)")
      ->required()
      ->check(CLI::Range(1, 16));
  cli::add_dds_flags(app, o.domain, o.profile);
  cli::RealtimeOptions rt;
  cli::add_realtime_flags(app, rt);
  app.add_option("--scenario-timeout-s", scenario_s, "How long to wait for the scenario")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--ready-timeout-s", ready_s, "How long to wait for the plant to match")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--idle-timeout-s", idle_s, "Give up when no plant state arrives for this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  o.scenario_timeout = std::chrono::seconds(scenario_s);
  o.ready_timeout = std::chrono::seconds(ready_s);
  o.idle_timeout = std::chrono::seconds(idle_s);
  return cli::run_service("armloop-controller", [&] {
    cli::apply_realtime(rt);
    return controller::run_controller_node(o);
  });
}
