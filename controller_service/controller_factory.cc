#include "controller_service/controller_factory.h"

#include "controller_service/computed_torque.h"
#include "controller_service/fixed_pid.h"
#include "controller_service/neuro_ff.h"
#include "controller_service/neuro_pid.h"

namespace armloop::controller {

std::unique_ptr<JointController> make_controller(const ControllerSpec& spec,
                                                 const plant::ArmParams& arm, int joint) {
  switch (spec.kind) {
    case ControllerSpec::Kind::kFixedPid:
      return std::make_unique<FixedPid>(spec.gains, spec.torque_limit);
    case ControllerSpec::Kind::kNeuroPid:
      return std::make_unique<NeuroPid>(spec.neuro);
    case ControllerSpec::Kind::kNeuroFf:
      return std::make_unique<NeuroFf>(spec.ff);
    case ControllerSpec::Kind::kComputedTorque:
      return std::make_unique<ComputedTorque>(arm, joint, spec.ct_omega, spec.ct_nominal_payload);
  }
  return nullptr;
}

}  // namespace armloop::controller
