#include "controller_service/computed_torque.h"

#include <cmath>

#include "common/errors.h"

namespace armloop::controller {

ComputedTorque::ComputedTorque(const plant::ArmParams& nominal_arm, int joint, double omega,
                               double nominal_payload_kg)
    : model_(nominal_arm),
      joint_(joint),
      kp_(omega * omega),
      kd_(2.0 * omega),
      payload_(nominal_payload_kg) {
  if (joint < 0 || joint >= model_.joint_count()) {
    throw ConfigError("computed_torque: joint " + std::to_string(joint + 1) + " not in the arm");
  }
  if (!std::isfinite(omega) || omega <= 0.0) {
    throw ConfigError("computed_torque.omega_rad_s: must be finite and > 0, got " +
                      std::to_string(omega));
  }
  if (!std::isfinite(nominal_payload_kg) || nominal_payload_kg < 0.0) {
    throw ConfigError("computed_torque.nominal_payload_kg: must be finite and >= 0");
  }
}

JointOutput ComputedTorque::step(const JointInput& in) {
  JointOutput out;
  const ArmSignals* arm = in.arm;
  if (arm == nullptr || !arm->q.allFinite() || !arm->qdot.allFinite()) {
    ++guard_events_;
    out.u = last_u_;
    return out;
  }
  const JointVector e = arm->q - arm->q_d;
  const JointVector e_dot = arm->qdot - arm->qdot_d;
  const JointVector v = arm->qddot_d - kd_ * e_dot - kp_ * e;
  // τ = M̂ v + Ĉ q̇ + Ĝ = inverse dynamics of the nominal model at q̈ = v.
  const JointVector tau = model_.inverse_dynamics(arm->q, arm->qdot, v, payload_);
  out.u = last_u_ = tau[joint_];
  return out;
}

}  // namespace armloop::controller
