// Reads a scenario file (protobuf text format) and resolves it into a RunConfig. Every error is
// a ConfigError "path:line: field: reason" (syntax errors from the parser, value errors from
// resolve_scenario with the line of the offending field).
#pragma once

#include <string>

#include "supervisor/run_config.h"

namespace armloop::supervisor {

RunConfig load_scenario(const std::string& path);

}  // namespace armloop::supervisor
