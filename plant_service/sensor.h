// What the plant reports: the true state plus optional seeded Gaussian noise and encoder
// quantization (the paper's conclusion claims robustness to noisy measurements). Deterministic
// for a given seed, so in-process and distributed runs see the same noise.
#pragma once

#include <cstdint>
#include <random>

#include "common/joint_vector.h"

namespace armloop::plant {

struct SensorParams {
  double q_noise_rad = 0.0;       // σ of the noise on q [rad]
  double qdot_noise_rad_s = 0.0;  // σ of the noise on q̇ [rad/s]
  double q_quantum_rad = 0.0;     // encoder resolution [rad]; 0 = none
  std::uint64_t seed = 0;
};

class Sensor {
 public:
  explicit Sensor(const SensorParams& params);
  // Measures (q, q̇) into (q_meas, qdot_meas); draws noise only when configured.
  void measure(const JointVector& q, const JointVector& qdot, JointVector& q_meas,
               JointVector& qdot_meas);

 private:
  SensorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace armloop::plant
