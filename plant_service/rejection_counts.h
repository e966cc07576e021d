// The command gate's refusals on the wire (LoopStatistics.rejected_*, summary.json `rejected`):
// one table that the plant writes them with and the recorder reads them back with.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "idl/armloop.h"
#include "plant_service/command_gate.h"

namespace armloop::plant {

// Each reason's count of `gate` into `s`.
void set_rejections(const CommandGate& gate, msg::LoopStatistics& s);
// (name, count) per reason, in the gate's order ("wrong_run", "joint", ..., "foreign_writer").
std::vector<std::pair<std::string, std::uint64_t>> rejections_of(const msg::LoopStatistics& s);

}  // namespace armloop::plant
