// The scenario over DDS (armloop/scenario, durable): the supervisor publishes it, the plant and
// every controller wait for it and resolve it with the same code as the in-process runner.
#pragma once

#include <chrono>
#include <string>

#include "common/dds_participant.h"
#include "idl/armloopPubSubTypes.h"
#include "supervisor/run_config.h"

namespace armloop::supervisor {

struct ReceivedScenario {
  msg::RunScenario sample;
  RunConfig cfg;
};

// Waits up to `timeout` for a RunScenario and resolves it. Throws std::runtime_error on timeout
// or stop request, ConfigError ("file:line: field: reason") if it does not resolve.
ReceivedScenario wait_for_scenario(dds::Participant& participant,
                                   std::chrono::milliseconds timeout);

}  // namespace armloop::supervisor
