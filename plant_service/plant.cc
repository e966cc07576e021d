#include "plant_service/plant.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace armloop::plant {

void rk4_step(const ArmDynamics& dynamics, double dt, const JointVector& tau, double payload_kg,
              JointVector& q, JointVector& qdot) {
  // State x = (q, q̇), ẋ = (q̇, q̈(q, q̇, τ)).
  const JointVector k1_q = qdot;
  const JointVector k1_v = dynamics.acceleration(q, qdot, tau, payload_kg);
  const JointVector q2 = q + 0.5 * dt * k1_q, v2 = qdot + 0.5 * dt * k1_v;
  const JointVector k2_q = v2;
  const JointVector k2_v = dynamics.acceleration(q2, v2, tau, payload_kg);
  const JointVector q3 = q + 0.5 * dt * k2_q, v3 = qdot + 0.5 * dt * k2_v;
  const JointVector k3_q = v3;
  const JointVector k3_v = dynamics.acceleration(q3, v3, tau, payload_kg);
  const JointVector q4 = q + dt * k3_q, v4 = qdot + dt * k3_v;
  const JointVector k4_q = v4;
  const JointVector k4_v = dynamics.acceleration(q4, v4, tau, payload_kg);
  q += (dt / 6.0) * (k1_q + 2.0 * k2_q + 2.0 * k3_q + k4_q);
  qdot += (dt / 6.0) * (k1_v + 2.0 * k2_v + 2.0 * k3_v + k4_v);
}

Plant::Plant(const ArmParams& params, const JointVector& q0, const JointVector& qdot0,
             double payload_kg)
    : dynamics_(params) {
  const int n = dynamics_.joint_count();
  if (q0.size() != n || qdot0.size() != n) {
    std::ostringstream msg;
    msg << "plant initial state: expected " << n << " joint angles and rates, got " << q0.size()
        << " and " << qdot0.size();
    throw ConfigError(msg.str());
  }
  if (!q0.allFinite() || !qdot0.allFinite()) {
    throw ConfigError("plant initial state: q and q̇ must be finite");
  }
  if (!std::isfinite(payload_kg) || payload_kg < 0.0) {
    throw ConfigError("plant payload: must be finite and >= 0 kg, got " +
                      std::to_string(payload_kg));
  }
  state_.q = q0;
  state_.qdot = qdot0;
  state_.payload_kg = payload_kg;
}

void Plant::step(const JointVector& tau) {
  rk4_step(dynamics_, dynamics_.dt(), tau, state_.payload_kg, state_.q, state_.qdot);
  ++state_.step;
}

bool Plant::set_payload(double kg) {
  if (!std::isfinite(kg) || kg < 0.0) return false;
  state_.payload_kg = kg;
  return true;
}

}  // namespace armloop::plant
