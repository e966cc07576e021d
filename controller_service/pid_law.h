// The discrete PID law of eq. (3), with its state (the error sum and the previous error).
//
//   u(k) = K1(k) ε(k) + K2(k) Σ_{l=0..k} ε(l) + K3(k) (ε(k) - ε(k-1)),   ε = q - q_d
//
// Conventions the paper leaves open (docs/method.md): the sum includes ε(k); at k = 0,
// ε(k-1) = ε(0), so the first derivative term is 0 (no derivative kick).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "controller_service/pid_gains.h"

namespace armloop::controller {

class PidLaw {
 public:
  // h = ∂u/∂K = (ε(k), Σε, Δε): the regressor of eq. 16.
  using Regressor = Eigen::Vector3d;

  // Advances the state with ε(k) and returns the regressor h(k); u(k) = gains·h(k).
  const Regressor& advance(double error) {
    if (!started_) {
      previous_error_ = error;
      started_ = true;
    }
    sum_ += error;
    h_ << error, sum_, error - previous_error_;
    previous_error_ = error;
    return h_;
  }
  // u = gains·h of the step just advanced, with conditional integration (anti-windup): when |u|
  // is beyond `limit` and this step's integration pushed it further out, the step's error is
  // taken out of the sum again (h and u with it). The plant clamps |u| to the limit anyway; the
  // sum must not grow meanwhile, or the joint overshoots by as much once the error turns
  // (docs/faults.md: after a long outage the arm spun, 6.4 rad). No limit: u = gains·h.
  // `offset`: a torque added to the PID's (a feed-forward), so that the limit is on the sum.
  double saturate(const PidGains& gains, const std::optional<double>& limit, double offset = 0.0) {
    const double u = gains.dot(h_);
    const double total = u + offset;
    if (!limit || !(std::abs(total) > *limit)) return u;
    const double integral = gains[1] * h_[0];  // this step's integration's share of u
    if ((total > 0) != (integral > 0) || integral == 0.0) return u;
    sum_ -= h_[0];
    h_[1] = sum_;
    return gains.dot(h_);
  }
  const Regressor& regressor() const { return h_; }
  double error_sum() const { return sum_; }
  double previous_error() const { return previous_error_; }
  // Bumpless transfer: the next advance(error) gives a regressor whose u = gains·h equals
  // `u_target` — no derivative kick (previous error = error) and the error sum set to match
  // (left at 0 if the integral gain is 0 or the result is not finite).
  void align(double error, const PidGains& gains, double u_target) {
    started_ = true;
    previous_error_ = error;
    const double sum_after = (u_target - gains[0] * error) / gains[1];
    sum_ = (gains[1] != 0.0 && std::isfinite(sum_after) ? sum_after : 0.0) - error;
  }
  // Restores a saved state (checkpoint resume).
  void restore(double error_sum, double previous_error) {
    sum_ = error_sum;
    previous_error_ = previous_error;
    started_ = true;
  }
  // Checkpoint fields (state_archive.h).
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    a(s.started_);
    a(s.sum_);
    a(s.previous_error_);
    a(s.h_);
  }

 private:
  bool started_ = false;
  double sum_ = 0.0;
  double previous_error_ = 0.0;
  Regressor h_ = Regressor::Zero();
};

}  // namespace armloop::controller
