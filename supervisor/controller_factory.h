// Builds the controller of each joint from its resolved spec.
#pragma once

#include <memory>

#include "controller_service/joint_controller.h"
#include "supervisor/run_config.h"

namespace armloop::supervisor {

// `joint` is 0-based. Throws ConfigError (bad parameters). Weight loading is done by the caller.
std::unique_ptr<controller::JointController> make_controller(const RunConfig& cfg, int joint);

}  // namespace armloop::supervisor
