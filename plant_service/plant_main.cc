// armloop-plant: the arm as a DDS participant. Waits for the supervisor's scenario, then steps the
// arm in lockstep with the joint controllers or on the wall clock (docs/architecture.md).
// Exit codes: 0 the run completed, 1 it failed (timeout, stop), 2 the scenario does not resolve.
#include <spdlog/spdlog.h>

#include <exception>

#include "common/cli.h"
#include "common/errors.h"
#include "common/stop_signal.h"
#include "plant_service/plant_node.h"

int main(int argc, char** argv) {
  using namespace armloop;
  CLI::App app{"armloop-plant: the simulated arm of an armloop run, over DDS", "armloop-plant"};
  std::string log_level = "info";
  cli::add_common_flags(app, ARMLOOP_VERSION, log_level);
  plant::PlantNodeOptions o;
  int scenario_s = 30, ready_s = 30, soft_ms = 100, hard_ms = 5000;
  cli::add_dds_flags(app, o.domain, o.profile);
  cli::RealtimeOptions rt;
  cli::add_realtime_flags(app, rt);
  app.add_option("--scenario-timeout-s", scenario_s, "How long to wait for the scenario")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--ready-timeout-s", ready_s, "How long to wait for every controller to match")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--soft-timeout-ms", soft_ms, "Lockstep: warn when a step waits longer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--hard-timeout-ms", hard_ms, "Lockstep: end the run when a step waits longer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  o.scenario_timeout = std::chrono::seconds(scenario_s);
  o.ready_timeout = std::chrono::seconds(ready_s);
  o.soft_timeout = std::chrono::milliseconds(soft_ms);
  o.hard_timeout = std::chrono::milliseconds(hard_ms);
  return cli::run_service("armloop-plant", [&] {
    cli::apply_realtime(rt);
    return plant::run_plant_node(o);
  });
}
