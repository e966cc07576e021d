// Builds a joint's controller from its resolved spec (controller_config.h).
#pragma once

#include <memory>

#include "controller_service/controller_config.h"
#include "controller_service/joint_controller.h"
#include "plant_service/arm_params.h"

namespace armloop::controller {

// `joint` is 0-based; `arm` is the run's (computed torque models it). Throws ConfigError (bad
// parameters). Weight loading is done by the caller (controller_setup.h).
std::unique_ptr<JointController> make_controller(const ControllerSpec& spec,
                                                 const plant::ArmParams& arm, int joint);

}  // namespace armloop::controller
