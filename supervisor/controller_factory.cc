#include "supervisor/controller_factory.h"

#include "controller_service/computed_torque.h"
#include "controller_service/fixed_pid.h"
#include "controller_service/neuro_pid.h"

namespace armloop::supervisor {

std::unique_ptr<controller::JointController> make_controller(const RunConfig& cfg, int joint) {
  const ControllerSpec& spec = cfg.controllers.at(static_cast<std::size_t>(joint));
  switch (spec.kind) {
    case ControllerSpec::Kind::kFixedPid:
      return std::make_unique<controller::FixedPid>(spec.gains);
    case ControllerSpec::Kind::kNeuroPid:
      return std::make_unique<controller::NeuroPid>(spec.neuro);
    case ControllerSpec::Kind::kComputedTorque:
      return std::make_unique<controller::ComputedTorque>(cfg.arm, joint, spec.ct_omega,
                                                          spec.ct_nominal_payload);
  }
  return nullptr;
}

}  // namespace armloop::supervisor
