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

// `joint` is 0-based. Throws ConfigError (bad parameters) or InputError (a checkpoint that cannot
// be read or does not fit the controller), naming the file.
// `weights_text`: when given, the checkpoint's text to use instead of reading spec.load_weights
// (the distributed controller gets it from the supervisor, not from a file of its host).
std::unique_ptr<JointController> build_controller(const contract::RunBasics& basics,
                                                  const ControllerSpec& spec, int joint,
                                                  const std::string* weights_text = nullptr);
ControllerSet build_controllers(const contract::RunBasics& basics,
                                const std::vector<ControllerSpec>& specs);

// The text of every checkpoint the scenario loads, per joint ("" where none): what the supervisor
// ships to the controllers. Throws ConfigError "scenario_path: checkpoint: reason" when one cannot
// be read, before anything starts.
std::vector<std::string> read_checkpoints(const std::vector<ControllerSpec>& specs,
                                          const std::string& scenario_path);

// Where a joint's checkpoint goes: its spec's save_weights, relative to run_dir; "" if the
// scenario asks for none.
std::string weights_target(const ControllerSpec& spec, const std::string& run_dir);

// Writes the checkpoint of joint `joint` (0-based) if its spec names one (relative paths are
// under run_dir). Throws InputError naming the file. Returns the path written, or "" if none.
std::string save_controller_weights(const std::string& scenario_name, const ControllerSpec& spec,
                                    int joint, const JointController& c,
                                    const std::string& run_dir);

}  // namespace armloop::controller
