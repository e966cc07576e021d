// One line of text per DDS sample, as `armloop echo` prints it (docs/tools.md): every field by
// name, ids in hex, an event's value in its kind's words ("payload 8 kg", "plant instance N").
// Pure: no DDS entity, no I/O.
#pragma once

#include <cstdint>
#include <string>

#include "idl/armloop.h"

namespace armloop::supervisor {

// A run or process id as 16 hex digits.
std::string hex_id(std::uint64_t id);
std::string event_kind_name(msg::EventKind k);
// What ScenarioEvent.value means for its kind, with its unit ("payload 8 kg", "plant instance
// 123", "controller instance 456", "value 0.5"); "" for the kinds without one.
std::string event_value(const msg::ScenarioEvent& e);

std::string sample_text(const msg::PlantState& s);
std::string sample_text(const msg::JointState& s);
std::string sample_text(const msg::JointCommand& c);
std::string sample_text(const msg::ParticipantStatus& s);
std::string sample_text(const msg::ScenarioEvent& e);
std::string sample_text(const msg::LoopStatistics& s);
std::string sample_text(const msg::RunScenario& s);
std::string sample_text(const msg::JointCheckpoint& c);

}  // namespace armloop::supervisor
