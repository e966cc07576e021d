// Sliding-mode learning pieces of section IV: surfaces (13, 14) and the smoothed switch (18).
#pragma once

#include <cmath>

namespace armloop::controller {

// v_δ(S) = S / (|S| + δ), eq. 18: a smooth stand-in for sign(S) in eqs. 15-17, |v_δ| < 1.
inline double v_delta(double s, double delta) { return s / (std::abs(s) + delta); }

// dv_δ/dS = δ / (|S| + δ)²  (S ≠ 0; continuous at 0 with value 1/δ).
inline double v_delta_derivative(double s, double delta) {
  const double d = std::abs(s) + delta;
  return delta / (d * d);
}

// Log-sigmoid f(x) = 1 / (1 + e^-x) of eq. 8, and f' = f (1 - f).
inline double log_sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }
inline double log_sigmoid_derivative(double x) {
  const double f = log_sigmoid(x);
  return f * (1.0 - f);
}

// S = ė + λ e (eqs. 13, 14), with ė the backward difference (e(k) - e(k-1)) / T. T is the step
// dt [s] when the surface is read in continuous time (ė per second), or 1 when it is read per
// sample (ė per step) — an open choice of the paper (docs/method.md). The first value has ė = 0.
class SlidingSurface {
 public:
  SlidingSurface(double lambda, double time_unit) : lambda_(lambda), dt_(time_unit) {}
  double update(double e) {
    const double e_dot = has_previous_ ? (e - previous_) / dt_ : 0.0;
    previous_ = e;
    has_previous_ = true;
    return value_ = e_dot + lambda_ * e;
  }
  double value() const { return value_; }
  void reset() {
    has_previous_ = false;
    value_ = 0.0;
  }
  // Checkpoint fields (state_archive.h).
  template <class Self, class A>
  static void visit_state(Self& s, A& a) {
    a(s.has_previous_);
    a(s.previous_);
    a(s.value_);
  }

 private:
  double lambda_, dt_;
  bool has_previous_ = false;
  double previous_ = 0.0;
  double value_ = 0.0;
};

}  // namespace armloop::controller
