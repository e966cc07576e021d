// The supervisor's own scenario parameters: what its metrics measure (run_config.cc reads them),
// a table of the Scenario message (run_contract/param_table.h). docs/scenario-parameters.md is
// generated from it.
#pragma once

#include "run_contract/param_table.h"

namespace armloop::supervisor::params {

inline constexpr contract::ParamSpec kScenarioSpecs[] = {
    {"transient_s", contract::ParamType::kDouble, contract::dflt(0.5), contract::ge(0),
     contract::lt(contract::kDuration), "s", "the metrics \"after the transient\" start here"},
    {"settle_band_rad", contract::ParamType::kDouble, contract::dflt(0.01), contract::gt(0),
     contract::kNoBound, "rad", "settling time: until |e| stays within this band"},
};
inline constexpr contract::ParamTable kScenario =
    contract::param_table("armloop.scenario.Scenario", "supervisor/run_config.cc", kScenarioSpecs);

}  // namespace armloop::supervisor::params
