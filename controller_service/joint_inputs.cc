#include "controller_service/joint_inputs.h"

namespace armloop::controller {

void sample_reference(const contract::RunBasics& run, std::uint64_t k, ArmSignals& arm,
                      JointVector& q_d_next) {
  const double dt = run.dt();
  const double t = static_cast<double>(k) * dt;
  run.reference.position(t, arm.q_d);
  run.reference.velocity(t, arm.qdot_d);
  run.reference.acceleration(t, arm.qddot_d);
  run.reference.position(t + dt, q_d_next);
}

JointInput joint_input(std::uint64_t k, int joint, const ArmSignals& arm,
                       const JointVector& q_d_next) {
  JointInput in;
  in.step = k;
  in.q = arm.q[joint];
  in.qdot = arm.qdot[joint];
  in.q_d = arm.q_d[joint];
  in.q_d_next = q_d_next[joint];
  in.arm = &arm;
  return in;
}

}  // namespace armloop::controller
