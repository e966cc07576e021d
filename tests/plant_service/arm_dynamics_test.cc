#include "plant_service/arm_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace armloop::plant {
namespace {

constexpr double kTol = 1e-10;

JointVector vec(std::initializer_list<double> v) {
  JointVector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

ArmParams chain(int n) {
  ArmParams p;
  p.link_lengths.clear();
  p.link_masses.clear();
  for (int i = 0; i < n; ++i) {
    p.link_lengths.push_back(0.3 + 0.05 * i);
    p.link_masses.push_back(6.0 - 0.5 * i);
  }
  return p;
}

// The textbook two-link point-mass model (e.g. Craig, Lewis et al.), written out independently:
//   M11 = (m1+m2) l1² + m2 l2² + 2 m2 l1 l2 c2,  M12 = m2 l2² + m2 l1 l2 c2,  M22 = m2 l2²
//   h1 = -m2 l1 l2 s2 (2 q̇1 q̇2 + q̇2²),  h2 = m2 l1 l2 s2 q̇1²
//   G1 = (m1+m2) g l1 c1 + m2 g l2 c12,  G2 = m2 g l2 c12
struct TwoLinkClosedForm {
  double l1 = 0.5, l2 = 0.5, m1 = 10.0, m2 = 8.0, g = 9.81;
  Eigen::Matrix2d M(const JointVector& q) const {
    const double c2 = std::cos(q[1]);
    Eigen::Matrix2d m;
    m(0, 0) = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * c2;
    m(0, 1) = m(1, 0) = m2 * l2 * l2 + m2 * l1 * l2 * c2;
    m(1, 1) = m2 * l2 * l2;
    return m;
  }
  Eigen::Vector2d h(const JointVector& q, const JointVector& v) const {
    const double s2 = std::sin(q[1]);
    return {-m2 * l1 * l2 * s2 * (2 * v[0] * v[1] + v[1] * v[1]), m2 * l1 * l2 * s2 * v[0] * v[0]};
  }
  Eigen::Vector2d G(const JointVector& q) const {
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    return {(m1 + m2) * g * l1 * c1 + m2 * g * l2 * c12, m2 * g * l2 * c12};
  }
};

TEST(ArmDynamicsTest, MatchesTheTwoLinkClosedFormToRoundOff) {
  const ArmDynamics dyn{ArmParams{}};
  TwoLinkClosedForm ref;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-5.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = vec({angle(rng), angle(rng)});
    const JointVector v = vec({rate(rng), rate(rng)});
    const Eigen::Matrix2d m = dyn.mass_matrix(q, 0.0);
    EXPECT_LT((m - ref.M(q)).cwiseAbs().maxCoeff(), kTol);
    EXPECT_LT((dyn.coriolis_torque(q, v, 0.0) - ref.h(q, v)).cwiseAbs().maxCoeff(), kTol);
    EXPECT_LT((dyn.gravity_torque(q, 0.0) - ref.G(q)).cwiseAbs().maxCoeff(), kTol);
  }
}

TEST(ArmDynamicsTest, PayloadAddsToTheLastLinksPointMass) {
  const ArmDynamics dyn{ArmParams{}};
  TwoLinkClosedForm heavy;
  heavy.m2 = 16.0;  // the paper's pick: 8 kg -> 16 kg
  const JointVector q = vec({-1.2, 0.7});
  EXPECT_LT((dyn.mass_matrix(q, 8.0) - heavy.M(q)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((dyn.gravity_torque(q, 8.0) - heavy.G(q)).cwiseAbs().maxCoeff(), kTol);
}

TEST(ArmDynamicsTest, MassMatrixIsSymmetricPositiveDefiniteOverAGrid) {
  for (int n : {2, 3, 6}) {
    const ArmDynamics dyn{n == 2 ? ArmParams{} : chain(n)};
    double min_eig = 1e9;
    for (double a = -M_PI; a <= M_PI; a += M_PI / 8) {
      for (double b = -M_PI; b <= M_PI; b += M_PI / 8) {
        JointVector q(n);
        for (int i = 0; i < n; ++i) q[i] = (i % 2 == 0) ? a : b;
        const JointMatrix m = dyn.mass_matrix(q, 0.0);
        ASSERT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-14);
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es{Eigen::MatrixXd(m)};
        min_eig = std::min(min_eig, es.eigenvalues().minCoeff());
      }
    }
    EXPECT_GT(min_eig, 0.0) << "n = " << n;
  }
}

TEST(ArmDynamicsTest, GravityTorqueHoldsTheArmStill) {
  const ArmDynamics dyn{ArmParams{}};
  const JointVector zero = JointVector::Zero(2);
  for (double a = -3.0; a <= 3.0; a += 0.5) {
    const JointVector q = vec({a, 0.3 - a});
    const JointVector qdd = dyn.acceleration(q, zero, dyn.gravity_torque(q, 0.0), 0.0);
    EXPECT_LT(qdd.cwiseAbs().maxCoeff(), 1e-12) << "q1 = " << a;
  }
}

TEST(ArmDynamicsTest, ForwardAndInverseDynamicsAreInverse) {
  for (int n : {2, 3, 6}) {
    ArmParams p = n == 2 ? ArmParams{} : chain(n);
    p.viscous_friction.assign(static_cast<std::size_t>(n), 0.3);
    const ArmDynamics dyn{p};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    JointVector q(n), v(n), a(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), v[i] = u(rng), a[i] = u(rng);
    const JointVector tau = dyn.inverse_dynamics(q, v, a, 1.5);
    EXPECT_LT((dyn.acceleration(q, v, tau, 1.5) - a).cwiseAbs().maxCoeff(), 1e-9) << "n = " << n;
  }
}

TEST(ArmDynamicsTest, PowerBalanceDotEnergyEqualsInputPower) {
  // Without friction dE/dt = q̇ᵀ τ. Check with a central difference of E along q̈(τ).
  for (int n : {2, 3, 6}) {
    const ArmDynamics dyn{n == 2 ? ArmParams{} : chain(n)};
    JointVector q(n), v(n), tau(n);
    for (int i = 0; i < n; ++i) q[i] = 0.2 * i - 0.5, v[i] = 0.7 - 0.3 * i, tau[i] = 3.0 - i;
    const JointVector a = dyn.acceleration(q, v, tau, 0.0);
    const double h = 1e-6;
    const double e_plus = dyn.energy(q + h * v + 0.5 * h * h * a, v + h * a, 0.0);
    const double e_minus = dyn.energy(q - h * v + 0.5 * h * h * a, v - h * a, 0.0);
    EXPECT_NEAR((e_plus - e_minus) / (2 * h), v.dot(tau), 1e-5) << "n = " << n;
  }
}

// Geared drives (ArmParams::drive_inertia): r²J_m on M's diagonal, in every quantity alike.
TEST(ArmDynamicsTest, DrivesAddTheirInertiaToTheDiagonalOnly) {
  for (int n : {2, 3, 6}) {
    const ArmParams direct = n == 2 ? ArmParams{} : chain(n);
    ArmParams geared = direct;
    for (int i = 0; i < n; ++i) geared.drive_inertia.push_back(0.05 * (i + 1));
    const ArmDynamics a{direct}, b{geared};
    JointVector q(n), drive(n);
    for (int i = 0; i < n; ++i) q[i] = 0.3 * i - 0.7, drive[i] = 0.05 * (i + 1);
    const JointMatrix diff = b.mass_matrix(q, 1.0) - a.mass_matrix(q, 1.0);
    EXPECT_LT((diff - JointMatrix(drive.asDiagonal())).cwiseAbs().maxCoeff(), 1e-14) << n;
    EXPECT_EQ(b.gravity_torque(q, 1.0), a.gravity_torque(q, 1.0));
  }
}

TEST(ArmDynamicsTest, WithDrivesForwardAndInverseAreInverseAndPowerBalances) {
  for (int n : {2, 3, 6}) {
    ArmParams p = n == 2 ? ArmParams{} : chain(n);
    for (int i = 0; i < n; ++i) p.drive_inertia.push_back(0.2 / (i + 1));
    const ArmDynamics dyn{p};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    JointVector q(n), v(n), a(n), tau(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), v[i] = u(rng), a[i] = u(rng), tau[i] = u(rng);
    const JointVector t = dyn.inverse_dynamics(q, v, a, 1.5);
    EXPECT_LT((dyn.acceleration(q, v, t, 1.5) - a).cwiseAbs().maxCoeff(), 1e-9) << "n = " << n;
    // dE/dt = q̇ᵀ τ (no friction): the rotors' ½ r²J_m q̇² is in the energy.
    const JointVector acc = dyn.acceleration(q, v, tau, 0.0);
    const double h = 1e-6;
    const double e_plus = dyn.energy(q + h * v + 0.5 * h * h * acc, v + h * acc, 0.0);
    const double e_minus = dyn.energy(q - h * v + 0.5 * h * h * acc, v - h * acc, 0.0);
    EXPECT_NEAR((e_plus - e_minus) / (2 * h), v.dot(tau), 1e-5) << "n = " << n;
  }
}

TEST(ArmDynamicsTest, ZeroDrivesAreDirectDriveBitForBit) {
  ArmParams p = chain(6);
  const ArmDynamics direct{p};
  p.drive_inertia.assign(6, 0.0);
  const ArmDynamics zero{p};
  JointVector q(6), v(6), tau(6);
  for (int i = 0; i < 6; ++i) q[i] = 0.1 * i, v[i] = 0.5 - 0.2 * i, tau[i] = 1.0 + i;
  EXPECT_EQ(zero.acceleration(q, v, tau, 2.0), direct.acceleration(q, v, tau, 2.0));
}

}  // namespace
}  // namespace armloop::plant
