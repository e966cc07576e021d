// The controllers of a run, ready to step: built from their resolved specs, with the weight
// checkpoints the scenario names loaded (load_weights), and their learned weights saved at the end
// (save_weights). The one place that does this, for the distributed controller service, the
// in-process runner and the tests alike.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controller_service/controller_config.h"
#include "controller_service/joint_controller.h"
#include "run_contract/run_basics.h"

namespace armloop::controller {

using ControllerSet = std::vector<std::unique_ptr<JointController>>;

// `joint` is 0-based. Throws ConfigError: bad parameters, or a checkpoint that cannot be read or
// does not fit the controller ("scenario:line: ...load_weights: file[:line:column]: reason").
// `weights_text`: when given, the checkpoint's text to use instead of reading spec.load_weights
// (the distributed controller gets it from the supervisor, not from a file of its host).
std::unique_ptr<JointController> build_controller(const contract::RunBasics& basics,
                                                  const ControllerSpec& spec, int joint,
                                                  const std::string* weights_text = nullptr);
ControllerSet build_controllers(const contract::RunBasics& basics,
                                const std::vector<ControllerSpec>& specs);

// The text of every checkpoint the scenario loads, per joint ("" where none): what the supervisor
// ships to the controllers. Each is read (a regular file within kMaxWeightsBytes) and parsed into
// its joint's controller, so that a bad one is refused before anything starts: ConfigError
// "scenario:line: controller[i].neuro_pid.load_weights: file[:line:column]: reason".
std::vector<std::string> read_checkpoints(const contract::RunBasics& basics,
                                          const std::vector<ControllerSpec>& specs);

// Where a joint's checkpoint goes: its spec's save_weights, relative to run_dir; "" if the
// scenario asks for none.
std::string weights_target(const ControllerSpec& spec, const std::string& run_dir);

// Writes the checkpoint of joint `joint` (0-based) if its spec names one (relative paths are
// under run_dir). Throws InputError naming the file. Returns the path written, or "" if none.
std::string save_controller_weights(const std::string& scenario_name, const ControllerSpec& spec,
                                    int joint, const JointController& c,
                                    const std::string& run_dir);

}  // namespace armloop::controller
