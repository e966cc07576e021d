// Reads a scenario file (protobuf text format) and resolves it into a RunConfig. Every error is
// a ConfigError "path:line: field: reason" (syntax errors from the parser, value errors from
// resolve_scenario with the line of the offending field).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "supervisor/run_config.h"

namespace armloop::supervisor {

// seed: when set, replaces the file's seed (initial weights, measurement noise): what
// `armloop run --seed` uses for seed studies without editing the scenario.
RunConfig load_scenario(const std::string& path, std::optional<std::uint64_t> seed = std::nullopt);

}  // namespace armloop::supervisor
