#include "plant_service/sensor.h"

#include <cmath>

#include "common/errors.h"

namespace armloop::plant {

Sensor::Sensor(const SensorParams& params) : params_(params), rng_(params.seed ^ 0x5eb50f1e5ULL) {
  if (!(params.q_noise_rad >= 0.0) || !(params.qdot_noise_rad_s >= 0.0) ||
      !(params.q_quantum_rad >= 0.0) || !std::isfinite(params.q_noise_rad) ||
      !std::isfinite(params.qdot_noise_rad_s) || !std::isfinite(params.q_quantum_rad)) {
    throw ConfigError("sensor: noise and quantum must be finite and >= 0");
  }
}

void Sensor::measure(const JointVector& q, const JointVector& qdot, JointVector& q_meas,
                     JointVector& qdot_meas) {
  q_meas = q;
  qdot_meas = qdot;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (params_.q_noise_rad > 0.0) q_meas[i] += params_.q_noise_rad * normal_(rng_);
    if (params_.qdot_noise_rad_s > 0.0) qdot_meas[i] += params_.qdot_noise_rad_s * normal_(rng_);
    if (params_.q_quantum_rad > 0.0) {
      q_meas[i] = params_.q_quantum_rad * std::round(q_meas[i] / params_.q_quantum_rad);
    }
  }
}

}  // namespace armloop::plant
