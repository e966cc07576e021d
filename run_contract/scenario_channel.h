// The scenario over DDS (armloop/scenario, durable): the supervisor publishes its file's text,
// and the plant and every controller wait for it, parse it and resolve the run's basics with the
// same code as the in-process runner; each then resolves its own part from `source`.
#pragma once

#include <chrono>
#include <string>

#include "common/dds_participant.h"
#include "idl/armloopPubSubTypes.h"
#include "run_contract/run_basics.h"
#include "run_contract/scenario_file.h"

namespace armloop::contract {

struct ReceivedScenario {
  msg::RunScenario sample;
  ScenarioSource source;
  RunBasics basics;
  // The writer of the scenario: the supervisor's. Its participant (the GUID's first 12 bytes) is
  // the only one whose events and recorder progress the plant takes (from_supervisor).
  WriterGuid writer{};
  bool from_supervisor(const WriterGuid& other) const;
  bool freerun() const { return sample.mode() == "freerun"; }
};

// Waits up to `timeout` for a RunScenario and resolves its basics. Throws std::runtime_error on
// timeout or stop request, ConfigError ("file:line: field: reason") if it does not resolve.
ReceivedScenario wait_for_scenario(dds::Participant& participant,
                                   std::chrono::milliseconds timeout);

}  // namespace armloop::contract
