#include "controller_service/neuro_pid.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace armloop::controller {
namespace {

inline bool finite(double x) { return std::isfinite(x); }

}  // namespace

NeuroPid::NeuroPid(const NeuroPidParams& params)
    : params_(params),
      surface_m_(params.lambda_m, params.surface_per_step ? 1.0 : params.dt),
      surface_h_(params.lambda_h, params.surface_per_step ? 1.0 : params.dt),
      surface_c_(params.lambda_u, params.surface_per_step ? 1.0 : params.dt) {
  params_.validate();
  std::mt19937_64 rng(params_.seed);
  learned_.phi.randomize(rng, params_.init_weight_scale);
  learned_.psi.randomize(rng, params_.init_weight_scale);
  learned_.gains = params_.initial_gains;
  learned_.theta.setZero();
  u_scale_ = std::max(std::abs(params_.initial_gains[0]) * params_.error_scale, 1e-9);
  nominal_sensitivity_ = 0.5 * params_.dt * params_.dt / params_.nominal_inertia;
  if (params_.normalized_units) {
    scales_ = SignalScales{params_.q_scale, params_.qdot_scale, u_scale_, 1.0};
  } else {
    scales_ = SignalScales{1.0, 1.0, 1.0, 0.0};  // raw SI inputs, no bias: the paper's networks
  }
}

NeuroPid::Prediction NeuroPid::predict(const PhiInput& a_phi, const PsiInput& a_psi, double q,
                                       double qdot, PhiNet::Hidden& f_phi,
                                       PsiNet::Hidden& f_psi) const {
  const double y = learned_.phi.forward(a_phi, f_phi) + learned_.psi.forward(a_psi, f_psi);
  // ∂y/∂u(k) through the u(k) entries of both arrays (eqs. 9-11: ∂A_r/∂u(k) = 1 there); the
  // input scaling divides u by scales_.u, hence the chain-rule factor.
  const double dy_du = (learned_.phi.input_derivative(f_phi, DelayOrders::kPhiU0) +
                        learned_.psi.input_derivative(f_psi, DelayOrders::kPsiU0)) /
                       scales_.u;
  const double persistence = q + qdot * params_.dt;
  switch (params_.predictor) {
    case Predictor::kNetwork:
      return {y, dy_du};
    case Predictor::kResidual:
      return {persistence + params_.output_scale * y, params_.output_scale * dy_du};
    case Predictor::kPersistence:
      break;
  }
  return {persistence, 0.0};
}

void NeuroPid::learn_model(double e_m) {
  if (params_.predictor == Predictor::kPersistence) return;
  // Learning error in the network's output units.
  const double e = params_.predictor == Predictor::kResidual ? e_m / params_.output_scale : e_m;
  const double v_m = v_delta(surface_m_.update(e), params_.delta);
  const double e_h = 0.5 * e * e;  // e_H, eq. 14
  const double v_h = v_delta(surface_h_.update(e_h), params_.delta);

  const auto update = [&](auto& net, const auto& f, const auto& a) {
    using Net = std::decay_t<decltype(net)>;
    // Eq. 15: Ẇ2_l = α_m v_δ(S_m) |e_m| f_l (per step: W2(k+1) = W2(k) + Ẇ2).
    const typename Net::Hidden dw2 = params_.alpha_m * v_m * std::abs(e) * f;
    typename Net::HiddenWeights dw1 = Net::HiddenWeights::Zero();
    switch (params_.hidden_rule) {
      case HiddenRule::kPaper: {
        // Eq. 17: Ẇ1_lr = β_m v_δ(S_H) |e_H| A_r / ((e_m W2_l + η)(1 - f_l) f_l).
        const auto denom = (e * net.w2.array() + params_.eta) * (1.0 - f.array()) * f.array();
        const typename Net::Hidden row = params_.beta_m * v_h * std::abs(e_h) / denom;
        dw1 = row * a.transpose();
        break;
      }
      case HiddenRule::kGradient: {
        // Same surface family, back-propagated factor multiplied in: bounded.
        const typename Net::Hidden row = params_.beta_m * v_m * std::abs(e) *
                                         (net.w2.array() * f.array() * (1.0 - f.array())).matrix();
        dw1 = row * a.transpose();
        break;
      }
      case HiddenRule::kFrozen:
        break;
    }
    if (dw2.allFinite() && dw1.allFinite()) {
      net.w2 += dw2;
      net.w1 += dw1;
      if (!net.all_finite()) {  // overflow: undo
        net.w2 -= dw2;
        net.w1 -= dw1;
        ++guard_events_;
      }
    } else {
      ++guard_events_;
    }
  };
  update(learned_.phi, f_phi_, a_phi_);
  update(learned_.psi, f_psi_, a_psi_);
}

bool NeuroPid::stop_rule_allows(double tracking_next, double error, double e_m) const {
  switch (params_.stop_rule) {
    case StopRule::kPaper:
      return std::abs(tracking_next) <= params_.stop_model_band &&
             std::abs(error) <= params_.stop_error_band;
    case StopRule::kModelError:
      return finite(e_m) && std::abs(e_m) <= params_.stop_model_band;
    case StopRule::kBand:
      return std::abs(tracking_next) <= params_.stop_model_band && finite(e_m) &&
             std::abs(e_m) <= params_.stop_model_band;
    case StopRule::kNever:
      break;
  }
  return true;
}

void NeuroPid::adapt_gains(double e_u_star, const PidLaw::Regressor& h) {
  const double sign = params_.gain_sign == GainSign::kLiteral ? 1.0 : -1.0;
  const double v_c = v_delta(surface_c_.value(), params_.delta);
  const double step = sign * params_.alpha_u * v_c * std::abs(e_u_star);
  if (params_.gain_form == GainForm::kAbsolute) {
    // Eq. 16: K̇_s = α_u v_δ(S_c) |e*_u| h_s.
    const PidGains next = learned_.gains + step * h;
    if (next.allFinite()) {
      learned_.gains = next;
    } else {
      ++guard_events_;
    }
    return;
  }
  // Relative gains K = K0 ⊙ (1 + θ); ∂u/∂θ_s = K0_s h_s, in torque units of u_scale.
  const Eigen::Vector3d h_units = params_.initial_gains.cwiseProduct(h) / u_scale_;
  const Eigen::Vector3d theta =
      (learned_.theta + step * h_units).cwiseMax(params_.theta_min).cwiseMin(params_.theta_max);
  if (theta.allFinite()) {
    learned_.theta = theta;
    learned_.gains = params_.initial_gains.cwiseProduct((1.0 + theta.array()).matrix());
  } else {
    ++guard_events_;
  }
}

void NeuroPid::leak_gains() {
  // Switching σ-modification, adapting or not: per gain, no leakage within M0 of K0, then a rate
  // rising to 1/τ_σ at 2 M0.
  const double m0 = params_.gain_leak_free;
  const double step_max = params_.dt / params_.gain_leak_time_s;
  for (int s = 0; s < 3; ++s) {
    const double k0 = params_.initial_gains[s];
    const double theta = params_.gain_form == GainForm::kAbsolute
                             ? (k0 != 0.0 ? learned_.gains[s] / k0 - 1.0 : 0.0)
                             : learned_.theta[s];
    const double a = std::abs(theta);
    if (a <= m0) continue;
    // Toward 0 by at most a tenth per step (τ_σ >= 10 dt): never across it.
    const double next = theta * (1.0 - step_max * std::min(1.0, a / m0 - 1.0));
    if (params_.gain_form == GainForm::kAbsolute) {
      learned_.gains[s] = k0 * (1.0 + next);
    } else {  // within the projection's [theta_min, theta_max], as the update keeps it
      learned_.theta[s] = std::clamp(next, params_.theta_min, params_.theta_max);
      learned_.gains[s] = k0 * (1.0 + learned_.theta[s]);
    }
  }
}

void NeuroPid::align(const JointInput& in, double u_now) {
  if (!finite(in.q) || !finite(in.q_d) || !finite(u_now)) return;
  // The memory a run starts with (delay lines, sliding surfaces, no pending prediction); the
  // learned weights and gains stay.
  const NeuroPid fresh(params_);
  history_ = fresh.history_;
  surface_m_ = fresh.surface_m_;
  surface_h_ = fresh.surface_h_;
  surface_c_ = fresh.surface_c_;
  a_phi_ = fresh.a_phi_;
  a_psi_ = fresh.a_psi_;
  f_phi_ = fresh.f_phi_;
  f_psi_ = fresh.f_psi_;
  q_hat_prev_ = fresh.q_hat_prev_;
  has_prediction_ = false;
  adapting_ = false;
  last_u_ = u_now;
  // The gains the next step uses (step 3 below, adapting_ now false).
  const bool use_initial = params_.takeover == Takeover::kFixedGains;
  pid_.align(in.q - in.q_d, use_initial ? params_.initial_gains : learned_.gains, u_now);
}

JointOutput NeuroPid::step_beside(const JointInput& in, double u_offset) {
  JointOutput out;
  if (!finite(in.q) || !finite(in.qdot) || !finite(in.q_d) || !finite(in.q_d_next)) {
    ++guard_events_;
    out.u = last_u_;
    return out;
  }

  // 1-2. Model error of the prediction made at k-1 (eq. 5), and model learning (15, 17).
  const double e_m = has_prediction_ ? in.q - q_hat_prev_ : kNoValue;
  if (has_prediction_) learn_model(e_m);

  // 3. PID law (3).
  history_.push_measurement(in.q, in.qdot);
  const double error = in.q - in.q_d;  // ε = q - q_d
  const PidLaw::Regressor& h = pid_.advance(error);
  const bool use_initial = params_.takeover == Takeover::kFixedGains && !adapting_;
  const PidGains& gains = use_initial ? params_.initial_gains : learned_.gains;
  // h loses its integration if the sum is saturated
  double u = pid_.saturate(gains, params_.torque_limit, u_offset);
  if (!finite(u)) {
    ++guard_events_;
    u = params_.initial_gains.dot(h);
    if (!finite(u)) u = 0.0;
  }
  history_.set_current_u(u + u_offset);  // the torque commanded, this PID's and the other's

  // 4. One-step-ahead prediction (4, 8) and control sensitivity (9-11).
  history_.compose(scales_, a_phi_, a_psi_);
  const Prediction p = predict(a_phi_, a_psi_, in.q, in.qdot, f_phi_, f_psi_);
  const bool model_ok = finite(p.q_hat_next) && finite(p.sensitivity);
  if (!model_ok) ++guard_events_;
  const double sensitivity =
      params_.sensitivity == Sensitivity::kNominal ? nominal_sensitivity_ : p.sensitivity;

  // 5. Virtual command error (7) with the control penalty (12).
  const double tracking_next = in.q_d_next - p.q_hat_next;
  double e_u_star;
  if (params_.normalized_units) {
    e_u_star = -(tracking_next / params_.error_scale) * (sensitivity / nominal_sensitivity_) +
               params_.rho * u / u_scale_;
  } else {
    e_u_star = -tracking_next * sensitivity + params_.rho * u;
  }
  if (model_ok) surface_c_.update(e_u_star);

  // 6. Gain adaptation (16) unless the stop rule holds.
  const bool active = model_ok && finite(e_u_star) && stop_rule_allows(tracking_next, error, e_m);
  if (active) adapt_gains(e_u_star, h);
  if (params_.gain_leak_time_s > 0.0) leak_gains();
  adapting_ = active;

  q_hat_prev_ = model_ok ? p.q_hat_next : in.q + in.qdot * params_.dt;
  has_prediction_ = model_ok;
  last_u_ = u;

  out.u = u;
  out.q_hat_next = p.q_hat_next;
  out.model_error = e_m;
  out.command_error = e_u_star;
  out.model_sensitivity = p.sensitivity;
  out.k1 = gains[0];
  out.k2 = gains[1];
  out.k3 = gains[2];
  out.adaptation_active = active;
  return out;
}

}  // namespace armloop::controller
