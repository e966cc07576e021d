// Baseline: computed torque on the nominal model (the model-based controller the paper's
// conclusion contrasts with). Centralized: it reads the whole arm's state (JointInput::arm).
//   τ = M̂(q) (q̈_d - K_d ė - K_p e) + Ĉ(q, q̇) q̇ + Ĝ(q),  e = q - q_d,  K_p = ω², K_d = 2ω
// The model assumes the nominal payload, so a payload change is a model mismatch for it.
#pragma once

#include "controller_service/joint_controller.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::controller {

class ComputedTorque final : public JointController {
 public:
  // `joint` is 0-based. Throws ConfigError for bad parameters.
  ComputedTorque(const plant::ArmParams& nominal_arm, int joint, double omega,
                 double nominal_payload_kg);
  JointOutput step(const JointInput& in) override;
  std::string name() const override { return "computed_torque"; }
  std::uint64_t guard_events() const override { return guard_events_; }

 private:
  plant::ArmDynamics model_;
  int joint_;
  double kp_, kd_, payload_;
  double last_u_ = 0.0;
  std::uint64_t guard_events_ = 0;
};

}  // namespace armloop::controller
