// Reference trajectories q_d(t), with the derivatives the computed-torque baseline needs.
// Every joint follows q_d,i(t) = offset + amplitude sin(2π t / period + phase); the paper's eq. 23
// is one such set (paper_eq23()).
#pragma once

#include <vector>

#include "common/joint_vector.h"

namespace armloop::contract {

struct Sinusoid {
  double offset_rad = 0.0;
  double amplitude_rad = 0.0;
  double period_s = 1.0;
  double phase_rad = 0.0;
};

class Reference {
 public:
  explicit Reference(std::vector<Sinusoid> joints) : joints_(std::move(joints)) {}
  // Eq. 23: q_d1 = -0.77 + 0.8 sin(2πt/4.8 - π/2), q_d2 = -0.8 - 0.8 sin(2πt/4.8 - π/2).
  static Reference paper_eq23();

  int joint_count() const { return static_cast<int>(joints_.size()); }
  const std::vector<Sinusoid>& joints() const { return joints_; }
  void position(double t, JointVector& q_d) const;
  void velocity(double t, JointVector& qdot_d) const;
  void acceleration(double t, JointVector& qddot_d) const;

 private:
  std::vector<Sinusoid> joints_;
};

}  // namespace armloop::contract
