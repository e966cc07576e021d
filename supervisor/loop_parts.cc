#include "supervisor/loop_parts.h"

#include <algorithm>

namespace armloop::supervisor {

void sample_reference(const RunConfig& cfg, std::uint64_t k, controller::ArmSignals& arm,
                      JointVector& q_d_next) {
  const double dt = cfg.dt();
  const double t = static_cast<double>(k) * dt;
  cfg.reference.position(t, arm.q_d);
  cfg.reference.velocity(t, arm.qdot_d);
  cfg.reference.acceleration(t, arm.qddot_d);
  cfg.reference.position(t + dt, q_d_next);
}

controller::JointInput joint_input(std::uint64_t k, int joint, const controller::ArmSignals& arm,
                                   const JointVector& q_d_next) {
  controller::JointInput in;
  in.step = k;
  in.q = arm.q[joint];
  in.qdot = arm.qdot[joint];
  in.q_d = arm.q_d[joint];
  in.q_d_next = q_d_next[joint];
  in.arm = &arm;
  return in;
}

double applied_torque(const RunConfig& cfg, double u) {
  return cfg.torque_limit ? std::clamp(u, -*cfg.torque_limit, *cfg.torque_limit) : u;
}

JointRow joint_row(double q, double qdot, double q_meas, double qdot_meas, double q_d,
                   double u_applied, const controller::JointOutput& out) {
  JointRow row;
  row.q = q;
  row.qdot = qdot;
  row.q_meas = q_meas;
  row.qdot_meas = qdot_meas;
  row.q_d = q_d;
  row.q_hat = out.q_hat_next;
  row.u = u_applied;
  row.k1 = out.k1;
  row.k2 = out.k2;
  row.k3 = out.k3;
  row.adapt = out.adaptation_active;
  row.e_m = out.model_error;
  row.e_u = out.command_error;
  row.sens_model = out.model_sensitivity;
  row.sens_true = controller::kNoValue;
  return row;
}

}  // namespace armloop::supervisor
