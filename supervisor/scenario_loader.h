// Reads a scenario file (protobuf text format) and resolves it into a RunConfig. Every error is
// a ConfigError "path:line: field: reason" (syntax errors from the parser, value errors from
// resolve_scenario with the line of the offending field).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "supervisor/run_config.h"

namespace armloop::supervisor {

// seed: when set, replaces the file's seed (initial weights, measurement noise): what
// `armloop run --seed` uses for seed studies without editing the scenario.
RunConfig load_scenario(const std::string& path, std::optional<std::uint64_t> seed = std::nullopt);
// The same from the file's text (as the supervisor ships it over DDS); `path` is where it was read
// from: it names the file in messages and anchors relative weight paths.
// `edit`, when given, changes the parsed scenario before it is resolved (a sweep's grid point).
RunConfig parse_scenario(const std::string& text, const std::string& path,
                         std::optional<std::uint64_t> seed = std::nullopt,
                         const std::function<void(scenario::Scenario&)>& edit = nullptr);
// The file's text; throws ConfigError naming it.
std::string read_scenario_text(const std::string& path);

}  // namespace armloop::supervisor
