// The discrete PID law of eq. (3), with its state (the error sum and the previous error).
//
//   u(k) = K1(k) ε(k) + K2(k) Σ_{l=0..k} ε(l) + K3(k) (ε(k) - ε(k-1)),   ε = q - q_d
//
// Conventions the paper leaves open (docs/method.md): the sum includes ε(k); at k = 0,
// ε(k-1) = ε(0), so the first derivative term is 0 (no derivative kick).
#pragma once

#include <Eigen/Core>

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
  const Regressor& regressor() const { return h_; }
  double error_sum() const { return sum_; }
  double previous_error() const { return previous_error_; }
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
