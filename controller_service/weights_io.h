// Weight checkpoints of the neuro-PID (idl/record.proto: WeightsCheckpoint, text format).
#pragma once

#include <string>

#include "controller_service/neuro_pid.h"

namespace armloop::controller {

// The checkpoint in text format, and writing such a text to a file.
std::string format_weights(const NeuroPid& pid, int joint, const std::string& scenario);
void write_weights_text(const std::string& path, const std::string& text);
// Throws InputError naming the file on I/O failure.
void save_weights(const std::string& path, const NeuroPid& pid, int joint,
                  const std::string& scenario);
// Throws InputError naming the file when it cannot be read, or its sizes or variant do not
// match `pid`.
NeuroPid::Learned load_weights(const std::string& path, const NeuroPid& pid);
// The same from a checkpoint's text (as a supervisor ships it over DDS); `path` names its origin.
NeuroPid::Learned parse_weights(const std::string& text, const std::string& path,
                                const NeuroPid& pid);
// The file's text; throws InputError naming it.
std::string read_weights_text(const std::string& path);

}  // namespace armloop::controller
