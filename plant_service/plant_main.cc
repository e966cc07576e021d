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
  cli::add_dds_flags(app, o.domain, o.profile);
  cli::RealtimeOptions rt;
  cli::add_realtime_flags(app, rt);
  cli::add_timeout_s(app, "--scenario-timeout-s", o.scenario_timeout,
                     "How long to wait for the scenario");
  cli::add_timeout_s(app, "--ready-timeout-s", o.ready_timeout,
                     "How long to wait for every controller to match");
  cli::add_timeout_ms(app, "--soft-timeout-ms", o.soft_timeout,
                      "Lockstep: warn when a step waits longer");
  cli::add_timeout_ms(app, "--hard-timeout-ms", o.hard_timeout,
                      "Lockstep: end the run when a step waits longer");
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  cli::apply_log_level(log_level);
  return cli::run_service("armloop-plant", rt, [&] { return plant::run_plant_node(o); });
}
