#include "controller_service/neuro_ff.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace armloop::controller {
namespace {

AccelerationModel::Config model_config(const NeuroFfParams& p) {
  p.validate();
  AccelerationModel::Config c;
  c.features = p.features();
  c.drift = p.drift;
  c.learn_hidden = p.learn_hidden;
  c.learn_gain = p.learn_gain;
  c.mu_output = p.mu_output;
  c.mu_hidden = p.mu_hidden;
  c.gain_min = p.gain_min;
  c.gain_max = p.gain_max;
  c.init_weight_scale = p.init_weight_scale;
  c.seed = p.seed;
  return c;
}

double limited(double u, const std::optional<double>& limit) {
  return limit ? std::clamp(u, -*limit, *limit) : u;
}

// The normalized neuro-PID from neuro_ff's gains, for the adaptive feedback.
NeuroPidParams adaptive_params(const NeuroFfParams& p) {
  NeuroPidParams q = NeuroPidParams::normalized();
  q.initial_gains = p.gains;
  q.nominal_inertia = p.nominal_inertia;
  q.dt = p.dt;
  q.torque_limit = p.torque_limit;
  q.seed = p.seed;
  return q;
}

}  // namespace

NeuroFf::NeuroFf(const NeuroFfParams& params)
    : params_(params),
      model_(model_config(params)),
      torque_unit_(params.nominal_inertia * params.accel_scale) {
  if (params_.adaptive_feedback) adaptive_.emplace(adaptive_params(params_));
  x_ = AccelerationModel::Features::Zero(params_.features());
  x_prev_ = x_;
}

void NeuroFf::features(const JointInput& in, bool measured, AccelerationModel::Features& x) const {
  const ArmSignals& arm = *in.arm;
  const int i = params_.joint;
  const double q = measured ? in.q : arm.q_d[i];
  const double qdot = measured ? in.qdot : arm.qdot_d[i];
  x[0] = 1.0;
  x[1] = std::sin(q);
  x[2] = std::cos(q);
  x[3] = qdot / params_.qdot_scale;
  int r = kOwnFeatures;
  const auto reference = [&](int j) {
    x[r++] = std::sin(arm.q_d[j]);
    x[r++] = std::cos(arm.q_d[j]);
    x[r++] = arm.qdot_d[j] / params_.qdot_scale;
    x[r++] = arm.qddot_d[j] / params_.accel_scale;
  };
  if (params_.inputs == FeedforwardInputs::kAllReferences) {
    for (int j = 0; j < params_.joint_count; ++j) reference(j);
  } else {
    reference(i);
  }
}

double NeuroFf::feedforward(const JointInput& in) {
  if (!params_.feedforward) return 0.0;
  features(in, false, x_);
  const double f = model_.drift(x_);
  const double u_ff =
      torque_unit_ * (in.arm->qddot_d[params_.joint] / params_.accel_scale - f) / model_.gain();
  if (!std::isfinite(u_ff)) {
    ++guard_events_;
    return 0.0;
  }
  return limited(u_ff, params_.torque_limit);
}

JointOutput NeuroFf::step(const JointInput& in) {
  JointOutput out;
  out.k1 = params_.gains[0];
  out.k2 = params_.gains[1];
  out.k3 = params_.gains[2];
  const int i = params_.joint;
  const bool finite = in.arm != nullptr && std::isfinite(in.q) && std::isfinite(in.qdot) &&
                      std::isfinite(in.q_d) && std::isfinite(in.arm->q_d[i]) &&
                      std::isfinite(in.arm->qdot_d[i]) && std::isfinite(in.arm->qddot_d[i]);
  if (!finite) {  // guard: repeat the last torque, change nothing
    ++guard_events_;
    out.u = last_u_;
    return out;
  }
  // 1. The last step's transition, now that its outcome q̇(k) is measured: only if it is one step
  // (a state skipped or refused in between would make a two-step difference).
  if (has_prev_ && in.step == step_prev_ + 1) {
    out.model_error = in.q - q_hat_prev_;
    const double a = (in.qdot - qdot_prev_) / (params_.dt * params_.accel_scale);
    if (!model_.learn(x_prev_, u_prev_, a)) ++guard_events_;
  }
  // 2-3. Feed-forward on the reference, the PID on ε, limited together.
  const double u_ff = feedforward(in);
  double u_pid = 0.0;
  if (adaptive_) {
    const JointOutput fb = adaptive_->step_beside(in, u_ff);
    u_pid = fb.u;
    out.k1 = fb.k1;
    out.k2 = fb.k2;
    out.k3 = fb.k3;
    out.adaptation_active = fb.adaptation_active;
    out.command_error = fb.command_error;
  } else {
    pid_.advance(in.q - in.q_d);
    u_pid = pid_.saturate(params_.gains, params_.torque_limit, u_ff);
  }
  const double u = limited(u_pid + u_ff, params_.torque_limit);
  // 4. The model's prediction at the measured state, for the record and the next step.
  features(in, true, x_prev_);
  const double u_n = u / torque_unit_;
  const double a_hat = params_.accel_scale * (model_.drift(x_prev_) + model_.gain() * u_n);
  const double half_dt2 = 0.5 * params_.dt * params_.dt;
  out.q_hat_next = in.q + in.qdot * params_.dt + half_dt2 * a_hat;
  out.model_sensitivity = half_dt2 * model_.gain() / params_.nominal_inertia;
  u_prev_ = u_n;
  step_prev_ = in.step;
  qdot_prev_ = in.qdot;
  q_hat_prev_ = out.q_hat_next;
  has_prev_ = true;
  out.u = last_u_ = u;
  return out;
}

void NeuroFf::align(const JointInput& in, double u_now) {
  if (in.arm == nullptr || !std::isfinite(in.q) || !std::isfinite(in.q_d) ||
      !std::isfinite(u_now)) {
    return;
  }
  const double u_ff = feedforward(in);
  if (adaptive_) {
    adaptive_->align(in, u_now - u_ff);
  } else {
    pid_.align(in.q - in.q_d, params_.gains, u_now - u_ff);
  }
  has_prev_ = false;  // the transition from the checkpoint's step is not this one
  last_u_ = u_now;
}

}  // namespace armloop::controller
