// Checks of scenario fields while a process resolves its part of the run: each failure is a
// ConfigError "file:line: path: reason", the locator supplying "file:line" (scenario_file.h).
#pragma once

#include <google/protobuf/message.h>

#include <cmath>
#include <functional>
#include <string>

namespace armloop::contract {

// Names the place of a field in the scenario file for error messages: "file:line".
// `path` is the field path as written ("controller[1].neuro_pid.alpha_u").
using Locator =
    std::function<std::string(const google::protobuf::Message& parent, const std::string& field,
                              int index, const std::string& path)>;

class FieldCheck {
 public:
  // Relative weight paths are taken relative to `base_dir`.
  FieldCheck(Locator where, std::string base_dir)
      : where_(std::move(where)), base_(std::move(base_dir)) {}

  // "file:line: path": where a message about the field starts (fail() throws with it).
  std::string at(const google::protobuf::Message& parent, const std::string& field, int index,
                 const std::string& path) const {
    return where_(parent, field, index, path) + ": " + path;
  }
  [[noreturn]] void fail(const google::protobuf::Message& parent, const std::string& field,
                         int index, const std::string& path, const std::string& reason) const;
  void check(bool ok, const google::protobuf::Message& parent, const std::string& field,
             const std::string& path, const std::string& reason, int index = -1) const {
    if (!ok) fail(parent, field, index, path, reason);
  }
  // A value as the messages print it ("0.002", "-1").
  static std::string num(double v);
  // `p` relative to the scenario's folder, or as is when absolute; "" stays "".
  std::string path_of(const std::string& p) const;

 private:
  Locator where_;
  std::string base_;
};

inline bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace armloop::contract
