// A joint's input that moves (a slow sinusoid with a small fast ripple, the reference a little
// ahead): what the controller tests step a controller with when the plant is beside the point.
#pragma once

#include <cmath>
#include <cstdint>

#include "controller_service/joint_controller.h"

namespace armloop::controller::fixtures {

inline JointInput moving_input(std::uint64_t k) {
  JointInput in;
  in.step = k;
  const double t = 0.002 * static_cast<double>(k);
  in.q = 0.3 * std::sin(2.0 * t) + 0.01 * std::cos(37.0 * t);
  in.qdot = 0.6 * std::cos(2.0 * t);
  in.q_d = 0.3 * std::sin(2.0 * t + 0.05);
  in.q_d_next = 0.3 * std::sin(2.0 * (t + 0.002) + 0.05);
  return in;
}

}  // namespace armloop::controller::fixtures
