// The predictive feed-forward variant of one joint (docs/method.md, "The predictive feed-forward
// variant"): the feedback PID of eq. 3, plus a torque from the joint's model inverted on the
// reference. Decentralized: it measures only its own joint; it reads the reference of every joint
// (JointInput::arm's q_d, q̇_d, q̈_d: known to all, it is in the scenario), never their states.
//
// Per step k:
//   1. the model learns the last step's transition: x(k−1), u(k−1) → a(k−1) = (q̇(k) − q̇(k−1))/dt
//      (acceleration_model.h; NLMS);
//   2. u_ff(k) = J (q̈_d(k) − f(x_d(k))) / g, x_d: x with the joint's own q, q̇ replaced by the
//      reference's — the model â = f + g u solved for the reference acceleration;
//   3. u(k) = PID(ε(k)) + u_ff(k), limited to the torque limit (the PID stops integrating beyond
//      it); with adaptive feedback, the normalized neuro-PID's u(k) (eqs. 3-18, its gains adapting
//      from the same K0) instead of the fixed PID's;
//   4. q̂(k+1) = q + q̇ dt + ½ dt² â(k) and ∂q̂(k+1)/∂u(k) = ½ dt² g / J for the record.
// NaN/Inf guard: a non-finite measurement or reference repeats the last torque and changes no
// state; a learning update with a non-finite entry is discarded; a non-finite feed-forward is
// dropped for that step. Each counts one guard event.
#pragma once

#include <cstdint>
#include <optional>

#include "controller_service/acceleration_model.h"
#include "controller_service/joint_controller.h"
#include "controller_service/neuro_ff_params.h"
#include "controller_service/neuro_pid.h"
#include "controller_service/pid_law.h"
#include "controller_service/state_archive.h"

namespace armloop::controller {

class NeuroFf final : public StatefulController<NeuroFf> {
 public:
  // Validates (throws ConfigError) and draws the hidden layer from params.seed.
  explicit NeuroFf(const NeuroFfParams& params);

  JointOutput step(const JointInput& in) override;
  std::string name() const override {
    return params_.adaptive_feedback ? "neuro_ff/adaptive" : "neuro_ff";
  }
  std::uint64_t guard_events() const override {
    return guard_events_ + (adaptive_ ? adaptive_->guard_events() : 0);
  }
  void align(const JointInput& in, double u_now) override;

  const AccelerationModel& model() const { return model_; }
  const NeuroFfParams& params() const { return params_; }
  // The adaptive feedback (feedback adaptive), or null; its learned part goes in the weight
  // checkpoint beside the model.
  const NeuroPid* adaptive_feedback() const { return adaptive_ ? &*adaptive_ : nullptr; }
  NeuroPid* adaptive_feedback() { return adaptive_ ? &*adaptive_ : nullptr; }
  // Starts from a saved model (weights_io.h): false, changing nothing, if it does not fit.
  bool restore_model(const AccelerationModel::HiddenWeights& w1,
                     const AccelerationModel::OutputWeights& w2, double gain) {
    return model_.restore(w1, w2, gain);
  }

 private:
  friend class StatefulController<NeuroFf>;
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    AccelerationModel::visit_state(s.model_, a);
    PidLaw::visit_state(s.pid_, a);
    if (s.adaptive_) a(*s.adaptive_);
    a(s.x_prev_);
    a(s.u_prev_);
    a(s.step_prev_);
    a(s.qdot_prev_);
    a(s.q_hat_prev_);
    a(s.has_prev_);
    a(s.last_u_);
    a(s.guard_events_);
  }

  // x(k) at the measured state (own = true) or with the joint's own q, q̇ at the reference.
  void features(const JointInput& in, bool measured, AccelerationModel::Features& x) const;
  // u_ff at `in`; 0 when the feed-forward is off or not finite (then a guard event).
  double feedforward(const JointInput& in);

  NeuroFfParams params_;
  AccelerationModel model_;
  double torque_unit_;  // J · accel_scale [N·m]: one normalized torque unit
  PidLaw pid_;
  std::optional<NeuroPid> adaptive_;  // the adaptive feedback, when chosen (instead of pid_)

  AccelerationModel::Features x_, x_prev_;  // x(k), x(k−1)
  double u_prev_ = 0.0;                     // u(k−1), normalized
  std::uint64_t step_prev_ = 0;             // k−1
  double qdot_prev_ = 0.0;                  // q̇(k−1) [rad/s]
  double q_hat_prev_ = 0.0;                 // q̂(k), predicted at k−1
  bool has_prev_ = false;
  double last_u_ = 0.0;
  std::uint64_t guard_events_ = 0;
};

}  // namespace armloop::controller
