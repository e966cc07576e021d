// Gains of the discrete PID of eq. (3) and their default: a triple pole at ω on a nominal inertia.
#pragma once

#include <Eigen/Core>

namespace armloop::controller {

// (K1, K2, K3) of eq. 3: u = K1 ε(k) + K2 Σ_{l<=k} ε(l) + K3 (ε(k) - ε(k-1)), ε = q - q_d.
using PidGains = Eigen::Vector3d;

// Pole placement for J q̈ = u with the discrete PID above: the continuous PID
// u = -(3Jω² e + Jω³ ∫e + 3Jω ė) puts a triple pole at s = -ω; discretized with the sum
// ∫e ≈ dt Σε and ė ≈ Δε/dt:
//   K1 = -3 J ω²,  K2 = -J ω³ dt,  K3 = -3 J ω / dt      (negative because ε = q - q_d).
// Throws ConfigError unless J, ω, dt are finite and > 0.
PidGains triple_pole_gains(double nominal_inertia, double omega, double dt);

// Nominal inertias of the paper's arm when a scenario gives none: J = (10, 2) kg·m². J2 = m2 l2²;
// J1 = 10 is M11 = (m1+m2) l1² + m2 l2² + 2 m2 l1 l2 cos q2 at cos q2 ≈ 0.9 (M11 spans 2.5..10.5).
inline constexpr double kPaperNominalInertia[2] = {10.0, 2.0};

}  // namespace armloop::controller
