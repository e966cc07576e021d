// The neuro-adaptive PID of one joint (sections III-IV of the paper), decentralized: it reads only
// its own joint's q, q̇ and reference.
//
// Per step k (docs/method.md walks through it with the equation numbers):
//   1. e_m(k) = q(k) - q̂(k) (eq. 5), q̂(k) predicted at k-1;
//   2. model learning: output layers by eq. 15 on S_m (13), hidden layers by eq. 17 on S_H (14);
//   3. u(k) by the PID law (3) with the current gains;
//   4. q̂(k+1) = Φ̂(A^Φ(k)) + Ψ̂(A^Ψ(k)) (eqs. 4, 8) and ∂q̂(k+1)/∂u(k) (eqs. 9-11);
//   5. e*_u(k+1) = -(q_d(k+1) - q̂(k+1)) ∂q̂/∂u + ρ u (eqs. 7, 12);
//   6. unless the stop rule holds, the gains by eq. 16 on S_c (13).
// Options (NeuroPidParams) select the paper's literal reading or armloop's normalized variant.
//
// NaN/Inf guard (every variant): a learning update with a non-finite entry is discarded; a
// non-finite prediction or sensitivity stops adaptation for that step; a non-finite u is replaced
// by the initial gains' u (or 0); a non-finite measurement repeats the last finite torque and
// leaves every state untouched. Each counts one guard event.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "controller_service/joint_controller.h"
#include "controller_service/network_inputs.h"
#include "controller_service/neuro_pid_params.h"
#include "controller_service/pid_law.h"
#include "controller_service/sliding_mode.h"
#include "controller_service/state_archive.h"
#include "controller_service/two_layer_network.h"

namespace armloop::controller {

inline constexpr int kHiddenUnits = 10;  // S1 = 10, section V

class NeuroPid final : public StatefulController<NeuroPid> {
 public:
  using PhiNet = TwoLayerNetwork<DelayOrders::kPhiInputs, kHiddenUnits>;
  using PsiNet = TwoLayerNetwork<DelayOrders::kPsiInputs, kHiddenUnits>;

  // What a weight checkpoint holds: the learned model and gains.
  struct Learned {
    PhiNet phi;
    PsiNet psi;
    PidGains gains;         // K(k)
    Eigen::Vector3d theta;  // relative gain offsets (kRelative), else 0
  };

  // Validates (throws ConfigError) and draws the initial weights from params.seed.
  explicit NeuroPid(const NeuroPidParams& params);

  JointOutput step(const JointInput& in) override { return step_beside(in, 0.0); }
  // The same step with a torque `u_offset` added to this PID's by another part (neuro_ff's
  // feed-forward): the anti-windup limits the sum, and the model's input u(k) is the sum; out.u
  // is this PID's part. With 0 it is step().
  JointOutput step_beside(const JointInput& in, double u_offset);
  std::string name() const override { return "neuro_pid/" + params_.variant; }
  std::uint64_t guard_events() const override { return guard_events_; }
  void align(const JointInput& in, double u_now) override;

  const NeuroPidParams& params() const { return params_; }
  const Learned& learned() const { return learned_; }
  // Starts from saved weights and gains (a checkpoint of the same variant).
  void restore(const Learned& learned) { learned_ = learned; }

  // The pure prediction for given inputs: q̂(k+1) and ∂q̂(k+1)/∂u(k) (exposed for tests).
  struct Prediction {
    double q_hat_next;
    double sensitivity;
  };
  Prediction predict(const PhiInput& a_phi, const PsiInput& a_psi, double q, double qdot,
                     PhiNet::Hidden& f_phi, PsiNet::Hidden& f_psi) const;
  const SignalScales& scales() const { return scales_; }

 private:
  friend class StatefulController<NeuroPid>;
  // Everything that evolves, for checkpoint and resume (state_archive.h).
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    a(s.learned_.phi.w1);
    a(s.learned_.phi.w2);
    a(s.learned_.psi.w1);
    a(s.learned_.psi.w2);
    a(s.learned_.gains);
    a(s.learned_.theta);
    JointHistory::visit_state(s.history_, a);
    PidLaw::visit_state(s.pid_, a);
    SlidingSurface::visit_state(s.surface_m_, a);
    SlidingSurface::visit_state(s.surface_h_, a);
    SlidingSurface::visit_state(s.surface_c_, a);
    a(s.a_phi_);
    a(s.a_psi_);
    a(s.f_phi_);
    a(s.f_psi_);
    a(s.q_hat_prev_);
    a(s.has_prediction_);
    a(s.adapting_);
    a(s.last_u_);
    a(s.guard_events_);
  }

  void learn_model(double e_m);
  void leak_gains();  // σ-modification toward K0 (NeuroPidParams::gain_leak_time_s)
  void adapt_gains(double e_u_star_units, const PidLaw::Regressor& h);
  bool stop_rule_allows(double tracking_next, double error, double e_m) const;

  NeuroPidParams params_;
  Learned learned_;
  SignalScales scales_;
  double u_scale_;              // [N·m] per normalized torque unit: |K0_1| · error_scale
  double nominal_sensitivity_;  // ½ dt² / J [rad/(N·m)]

  JointHistory history_;
  PidLaw pid_;
  SlidingSurface surface_m_, surface_h_, surface_c_;

  // The previous step's forward pass, for the learning rules of this step.
  PhiInput a_phi_ = PhiInput::Zero();
  PsiInput a_psi_ = PsiInput::Zero();
  PhiNet::Hidden f_phi_ = PhiNet::Hidden::Zero();
  PsiNet::Hidden f_psi_ = PsiNet::Hidden::Zero();
  double q_hat_prev_ = 0.0;
  bool has_prediction_ = false;
  bool adapting_ = false;  // adaptation was active at the previous step
  double last_u_ = 0.0;
  std::uint64_t guard_events_ = 0;
};

}  // namespace armloop::controller
