#include "controller_service/fixed_pid.h"

#include <cmath>

#include "common/errors.h"

namespace armloop::controller {

FixedPid::FixedPid(const PidGains& gains) : gains_(gains) {
  if (!gains_.allFinite()) throw ConfigError("fixed_pid: gains must be finite");
}

JointOutput FixedPid::step(const JointInput& in) {
  JointOutput out;
  out.k1 = gains_[0];
  out.k2 = gains_[1];
  out.k3 = gains_[2];
  if (!std::isfinite(in.q) || !std::isfinite(in.q_d)) {  // guard: repeat the last torque
    ++guard_events_;
    out.u = last_u_;
    return out;
  }
  out.u = last_u_ = gains_.dot(pid_.advance(in.q - in.q_d));
  return out;
}

}  // namespace armloop::controller
