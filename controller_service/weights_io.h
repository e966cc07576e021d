// Weight checkpoints of the neuro-PID and of neuro_ff (idl/record.proto: WeightsCheckpoint, text
// format).
#pragma once

#include <cstddef>
#include <string>

#include "controller_service/neuro_ff.h"
#include "controller_service/neuro_pid.h"

namespace armloop::controller {

// The largest checkpoint read: a neuro-PID's is about 6 KiB (two networks of 10 hidden units); a
// file far above it is not a checkpoint (/dev/zero once crashed the parser after 32 s).
inline constexpr std::size_t kMaxWeightsBytes = std::size_t{1} << 20;

// The checkpoint in text format, and writing such a text to a file.
std::string format_weights(const NeuroPid& pid, int joint, const std::string& scenario);
void write_weights_text(const std::string& path, const std::string& text);
// Throws InputError naming the file on I/O failure.
void save_weights(const std::string& path, const NeuroPid& pid, int joint,
                  const std::string& scenario);
// Throws InputError naming the file ("file:line:column: reason" for a syntax error) when it cannot
// be read, or its sizes or variant do not match `pid`.
NeuroPid::Learned load_weights(const std::string& path, const NeuroPid& pid);
// The same from a checkpoint's text (as a supervisor ships it over DDS); `path` names its origin.
NeuroPid::Learned parse_weights(const std::string& text, const std::string& path,
                                const NeuroPid& pid);
// neuro_ff's: its acceleration model. parse_ff_weights restores it into `ff`, or throws
// InputError naming the file when the text is not a neuro_ff checkpoint of this model's sizes.
std::string format_weights(const NeuroFf& ff, int joint, const std::string& scenario);
void parse_ff_weights(const std::string& text, const std::string& path, NeuroFf& ff);

// The checkpoint of whichever learning controller `c` is (neuro_pid, neuro_ff); "" for one that
// learns nothing.
std::string format_controller_weights(const JointController& c, int joint,
                                      const std::string& scenario);

// The file's text; throws InputError naming it when it cannot be opened, is not a regular file (a
// FIFO, a device: refused without blocking) or is larger than kMaxWeightsBytes.
std::string read_weights_text(const std::string& path);

}  // namespace armloop::controller
