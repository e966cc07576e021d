#include "supervisor/record_row.h"

namespace armloop::supervisor {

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
