// A scenario file (protobuf text format, idl/scenario.proto) parsed, with the place of every field
// kept: what each process of a run resolves its own part from (every one the run's basics; the
// plant its initial state, events and faults; a controller its joint's controller; the
// supervisor the whole), so that every error
// names the file and line of the field at fault: ConfigError "path:line: field: reason".
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "idl/scenario.pb.h"
#include "run_contract/field_check.h"

namespace armloop::contract {

class ScenarioSource {
 public:
  // Parses `text`; `path` is where it was read from (it names the file in messages and anchors
  // relative weight paths). `seed`, when set, replaces the file's seed (`armloop run --seed`);
  // `edit`, when given, changes the parsed scenario before anything resolves it (a sweep's grid
  // point). Throws ConfigError "path:line:column: message" on a syntax error.
  static ScenarioSource parse(const std::string& text, const std::string& path,
                              std::optional<std::uint64_t> seed = std::nullopt,
                              const std::function<void(scenario::Scenario&)>& edit = nullptr);

  const scenario::Scenario& proto() const;
  const std::string& path() const;
  // The checker every resolver of this scenario uses: "path:line" of a field, relative paths
  // taken from the file's folder.
  const FieldCheck& check() const;

 private:
  ScenarioSource() = default;  // only parse() makes one: never without its message
  struct Parsed;  // the message, its location tree and the checker that points into both
  std::shared_ptr<const Parsed> parsed_;
};

// The largest scenario file read: the shipped ones are under 2 KiB, and the longest conceivable
// one (16 links, a controller entry and events for each) some tens of KiB; above that it is not a
// scenario (/dev/zero, a log given by mistake) and reading it on would only cost time and memory.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;

// The file's text; throws ConfigError naming it when it cannot be opened, is not a regular file
// (a FIFO, a device: refused without blocking) or is larger than kMaxScenarioBytes.
std::string read_scenario_text(const std::string& path);

}  // namespace armloop::contract
