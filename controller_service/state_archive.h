// A controller's whole state as a flat array of doubles, for checkpoint and resume
// (docs/faults.md): the learned weights and gains, the delay lines, the PID memory, the sliding
// surfaces. Each stateful piece lists its fields once, in a static `visit_state(Self&, Archive&)`
// (Self const to save, mutable to load); StateSaver writes them in that order, StateLoader reads
// them back, StateCounter counts them. Allocation-free: the caller owns the array, so a snapshot
// can be taken on the per-step path. Doubles round-trip exactly; flags and counters are stored as
// doubles (counters below 2^53).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "controller_service/joint_controller.h"

namespace armloop::controller {

class StateCounter {
 public:
  void operator()(const double&) { ++n_; }
  void operator()(const bool&) { ++n_; }
  void operator()(const std::uint64_t&) { ++n_; }
  template <class Derived>
  void operator()(const Eigen::PlainObjectBase<Derived>& m) {
    n_ += static_cast<std::size_t>(m.size());
  }
  template <std::size_t N>
  void operator()(const std::array<double, N>&) {
    n_ += N;
  }
  // A controller inside another (neuro_ff's adaptive feedback): its whole state, in place.
  void operator()(const JointController& c) { n_ += c.state_size(); }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_ = 0;
};

class StateSaver {
 public:
  explicit StateSaver(double* out) : p_(out) {}
  void operator()(const double& x) { *p_++ = x; }
  void operator()(const bool& x) { *p_++ = x ? 1.0 : 0.0; }
  void operator()(const std::uint64_t& x) { *p_++ = static_cast<double>(x); }
  template <class Derived>
  void operator()(const Eigen::PlainObjectBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) *p_++ = m.data()[i];
  }
  template <std::size_t N>
  void operator()(const std::array<double, N>& a) {
    for (double x : a) *p_++ = x;
  }
  void operator()(const JointController& c) {
    c.save_state(p_);
    p_ += c.state_size();
  }

 private:
  double* p_;
};

class StateLoader {
 public:
  explicit StateLoader(const double* in) : p_(in) {}
  void operator()(double& x) { x = *p_++; }
  void operator()(bool& x) { x = *p_++ != 0.0; }
  void operator()(std::uint64_t& x) { x = static_cast<std::uint64_t>(*p_++); }
  template <class Derived>
  void operator()(Eigen::PlainObjectBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = *p_++;
  }
  template <std::size_t N>
  void operator()(std::array<double, N>& a) {
    for (double& x : a) x = *p_++;
  }
  // The outer restore_state has checked every value; the size is the controller's own.
  void operator()(JointController& c) {
    c.restore_state(p_, c.state_size());
    p_ += c.state_size();
  }

 private:
  const double* p_;
};

// JointController's state members for a controller Derived with a static
// `template <class Self, class A> void visit_state(Self&, A&)`.
template <class Derived>
class StatefulController : public JointController {
 public:
  std::size_t state_size() const final {
    StateCounter c;
    Derived::visit_state(self(), c);
    return c.size();
  }
  void save_state(double* out) const final {
    StateSaver s(out);
    Derived::visit_state(self(), s);
  }
  bool restore_state(const double* in, std::size_t size) final {
    if (size != state_size()) return false;
    for (std::size_t i = 0; i < size; ++i) {
      if (!std::isfinite(in[i])) return false;
    }
    StateLoader l(in);
    Derived::visit_state(static_cast<Derived&>(*this), l);
    return true;
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace armloop::controller
