// A record row from what the plant and a joint's controller report at one step: the one mapping
// from controller::JointOutput to JointRow, for the in-process runner and the recorder.
#pragma once

#include "controller_service/joint_controller.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

JointRow joint_row(double q, double qdot, double q_meas, double qdot_meas, double q_d,
                   double u_applied, const controller::JointOutput& out);

}  // namespace armloop::supervisor
