// Typed errors with context. Thrown at construction and load time, never on the per-step path.
#pragma once

#include <stdexcept>
#include <string>

namespace armloop {

// A parameter, flag or configuration file value is invalid. what() names the value and, when
// known, the place: "scenario.textproto:12: arm.links[1].mass_kg: must be > 0, got -3".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A data file (CSV, record) is malformed. what() gives "file:line: reason".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace armloop
