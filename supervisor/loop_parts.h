// The pieces of one closed-loop step that the in-process runner and the distributed services
// (armloop-plant, armloop-controller, armloop-supervisor) share, so that both compute every number
// with the same code in the same order: that is what makes a lockstep record bit-identical to the
// in-process one.
#pragma once

#include <cstdint>

#include "controller_service/joint_controller.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

// The reference at step k (t = k dt) into arm.q_d, qdot_d, qddot_d, and at k + 1 into q_d_next.
void sample_reference(const RunConfig& cfg, std::uint64_t k, controller::ArmSignals& arm,
                      JointVector& q_d_next);

// Joint i's controller input at step k from its measured state and the sampled reference.
controller::JointInput joint_input(std::uint64_t k, int joint, const controller::ArmSignals& arm,
                                   const JointVector& q_d_next);

// The torque the plant applies for a commanded u: clamped to the scenario's limit, if any.
double applied_torque(const RunConfig& cfg, double u);

// The record row of one joint and step.
JointRow joint_row(double q, double qdot, double q_meas, double qdot_meas, double q_d,
                   double u_applied, const controller::JointOutput& out);

}  // namespace armloop::supervisor
