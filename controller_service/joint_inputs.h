// What a joint's controller reads at step k, assembled the same way by the distributed
// controller service and the in-process runner, so that both compute every number with the same
// code in the same order: that is what makes a lockstep record bit-identical to the in-process one.
#pragma once

#include <cstdint>

#include "controller_service/joint_controller.h"
#include "run_contract/run_basics.h"

namespace armloop::controller {

// The reference at step k (t = k dt) into arm.q_d, qdot_d, qddot_d, and at k + 1 into q_d_next.
void sample_reference(const contract::RunBasics& run, std::uint64_t k, ArmSignals& arm,
                      JointVector& q_d_next);

// Joint i's controller input at step k from its measured state and the sampled reference.
JointInput joint_input(std::uint64_t k, int joint, const ArmSignals& arm,
                       const JointVector& q_d_next);

}  // namespace armloop::controller
