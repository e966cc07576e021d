// Gains of the discrete PID of eq. (3) and their default: a triple pole at ω on a nominal inertia.
#pragma once

#include <Eigen/Core>

#include "plant_service/arm_params.h"

namespace armloop::controller {

// (K1, K2, K3) of eq. 3: u = K1 ε(k) + K2 Σ_{l<=k} ε(l) + K3 (ε(k) - ε(k-1)), ε = q - q_d.
using PidGains = Eigen::Vector3d;

// Pole placement for J q̈ = u with the discrete PID above: the continuous PID
// u = -(3Jω² e + Jω³ ∫e + 3Jω ė) puts a triple pole at s = -ω; discretized with the sum
// ∫e ≈ dt Σε and ė ≈ Δε/dt:
//   K1 = -3 J ω²,  K2 = -J ω³ dt,  K3 = -3 J ω / dt      (negative because ε = q - q_d).
// Throws ConfigError unless J, ω, dt are finite and > 0.
PidGains triple_pole_gains(double nominal_inertia, double omega, double dt);

// The paper's arm's nominal inertias, (10, 2) kg·m², when a scenario gives none.
using plant::kPaperNominalInertia;

}  // namespace armloop::controller
