#include "run_contract/reference.h"

#include <cmath>

namespace armloop::contract {

Reference Reference::paper_eq23() {
  const double phase = -M_PI / 2.0;
  return Reference({{-0.77, 0.8, 4.8, phase}, {-0.8, -0.8, 4.8, phase}});
}

void Reference::position(double t, JointVector& q_d) const {
  q_d.resize(joint_count());
  for (int i = 0; i < joint_count(); ++i) {
    const Sinusoid& s = joints_[static_cast<std::size_t>(i)];
    q_d[i] = s.offset_rad + s.amplitude_rad * std::sin(2.0 * M_PI * t / s.period_s + s.phase_rad);
  }
}

void Reference::velocity(double t, JointVector& qdot_d) const {
  qdot_d.resize(joint_count());
  for (int i = 0; i < joint_count(); ++i) {
    const Sinusoid& s = joints_[static_cast<std::size_t>(i)];
    const double w = 2.0 * M_PI / s.period_s;
    qdot_d[i] = s.amplitude_rad * w * std::cos(w * t + s.phase_rad);
  }
}

void Reference::acceleration(double t, JointVector& qddot_d) const {
  qddot_d.resize(joint_count());
  for (int i = 0; i < joint_count(); ++i) {
    const Sinusoid& s = joints_[static_cast<std::size_t>(i)];
    const double w = 2.0 * M_PI / s.period_s;
    qddot_d[i] = -s.amplitude_rad * w * w * std::sin(w * t + s.phase_rad);
  }
}

}  // namespace armloop::contract
