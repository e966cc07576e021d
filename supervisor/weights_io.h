// Weight checkpoints of the neuro-PID (idl/record.proto: WeightsCheckpoint, text format).
#pragma once

#include <string>

#include "controller_service/neuro_pid.h"

namespace armloop::supervisor {

// Throws InputError naming the file on I/O failure.
void save_weights(const std::string& path, const controller::NeuroPid& pid, int joint,
                  const std::string& scenario);
// Throws InputError naming the file when it cannot be read, or its sizes or variant do not
// match `pid`.
controller::NeuroPid::Learned load_weights(const std::string& path,
                                           const controller::NeuroPid& pid);

}  // namespace armloop::supervisor
