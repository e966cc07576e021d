#include "controller_service/step_responder.h"

#include <cstddef>

#include "controller_service/joint_inputs.h"

namespace armloop::controller {

StepResponder::StepResponder(const contract::RunBasics& run, int joint, std::uint64_t run_id,
                             std::uint64_t controller_run_id, JointController& controller)
    : run_(run),
      run_id_(run_id),
      joint_(static_cast<std::uint16_t>(joint)),
      i_(joint - 1),
      controller_(controller) {
  arm_.q = JointVector::Zero(run.joint_count());
  arm_.qdot = JointVector::Zero(run.joint_count());
  command_.joint(joint_);
  command_.run_id(run_id_);
  command_.controller_run_id(controller_run_id);
}

bool StepResponder::take_arm(const msg::PlantState& arm, std::uint64_t k) {
  if (arm.run_id() != run_id_ || arm.step() != k) return false;
  for (int j = 0; j < run_.joint_count(); ++j) {
    arm_.q[j] = arm.q()[static_cast<std::size_t>(j)];
    arm_.qdot[j] = arm.qdot()[static_cast<std::size_t>(j)];
  }
  return true;
}

const msg::JointCommand& StepResponder::answer(const msg::JointState& state) {
  const std::uint64_t k = state.step();
  arm_.q[i_] = state.q();
  arm_.qdot[i_] = state.qdot();
  sample_reference(run_, k, arm_, q_d_next_);
  const JointInput in = joint_input(k, i_, arm_, q_d_next_);
  if (align_next_) {
    controller_.align(in, state.torque_applied());
    align_next_ = false;
  }
  const JointOutput out = controller_.step(in);
  command_.step(static_cast<std::uint32_t>(k));
  // Limited here as the in-process runner limits it: the plant refuses what exceeds the limit.
  command_.torque(run_.applied_torque(i_, out.u));
  msg::StepDiagnostics& d = command_.diagnostics();
  d.q_hat_next(out.q_hat_next);
  d.model_error(out.model_error);
  d.command_error(out.command_error);
  d.k1(out.k1);
  d.k2(out.k2);
  d.k3(out.k3);
  d.adaptation_active(out.adaptation_active);
  d.model_sensitivity(out.model_sensitivity);
  d.guard_events(controller_.guard_events());
  steps_ = k + 1;
  return command_;
}

}  // namespace armloop::controller
