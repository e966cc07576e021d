#include "controller_service/fixed_pid.h"

#include <cmath>

#include "common/errors.h"

namespace armloop::controller {

FixedPid::FixedPid(const PidGains& gains, std::optional<double> torque_limit)
    : gains_(gains), torque_limit_(torque_limit) {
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
  pid_.advance(in.q - in.q_d);
  out.u = last_u_ = pid_.saturate(gains_, torque_limit_);
  return out;
}

void FixedPid::align(const JointInput& in, double u_now) {
  if (!std::isfinite(in.q) || !std::isfinite(in.q_d) || !std::isfinite(u_now)) return;
  pid_.align(in.q - in.q_d, gains_, u_now);
  last_u_ = u_now;
}

}  // namespace armloop::controller
