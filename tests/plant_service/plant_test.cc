#include "plant_service/plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/errors.h"

namespace armloop::plant {
namespace {

JointVector vec2(double a, double b) {
  JointVector v(2);
  v << a, b;
  return v;
}

// Integrates the paper's arm from (q, q̇) with τ = 0 for `seconds` at step `dt`.
JointVector swing(double dt, double seconds, const JointVector& q0,
                  JointVector* qdot_out = nullptr) {
  ArmParams p;
  p.dt = dt;
  Plant plant(p, q0, JointVector::Zero(2));
  const auto steps = static_cast<long>(std::llround(seconds / dt));
  const JointVector tau = JointVector::Zero(2);
  for (long k = 0; k < steps; ++k) plant.step(tau);
  if (qdot_out) *qdot_out = plant.state().qdot;
  return plant.state().q;
}

TEST(PlantTest, EnergyIsConservedWithoutTorque) {
  // Released from the reference's start pose (q = (-1.57, 0)) plus an offset, so both joints
  // swing through large angles and rates for 10 s (5000 RK4 steps).
  Plant plant(ArmParams{}, vec2(-0.8, 0.6), JointVector::Zero(2));
  const double e0 = plant.dynamics().energy(plant.state().q, plant.state().qdot, 0.0);
  double max_drift = 0.0, max_rate = 0.0;
  for (int k = 0; k < 5000; ++k) {
    plant.step(JointVector::Zero(2));
    const double e = plant.dynamics().energy(plant.state().q, plant.state().qdot, 0.0);
    max_drift = std::max(max_drift, std::abs(e - e0));
    max_rate = std::max(max_rate, plant.state().qdot.cwiseAbs().maxCoeff());
  }
  RecordProperty("max_energy_drift_J", std::to_string(max_drift));
  std::printf("energy drift over 10 s: %.3e J (E0 = %.3f J, max |q̇| = %.2f rad/s)\n", max_drift, e0,
              max_rate);
  EXPECT_GT(max_rate, 3.0);  // the arm really moved
  EXPECT_LE(max_drift, 1e-6);
}

// The same for the 3- and 6-link arms of the shipped n-link scenarios (with a payload on the tool
// and, for 6 links, on an inner link): a chaotic multi-link pendulum for 10 s, released from rest
// with joint 1 at -0.8 rad and every other joint at `release_rad`. The bound is the same 1e-6 J;
// the figure is printed. With the payload on link 3 the light distal links whip (to 46 rad/s) and
// RK4's own error at dt = 2 ms reaches 1e-5 J; there the test asserts what tells a dynamics bug
// from integration error: the drift falls with dt like RK4's (÷16 per halving, ≥ 10 required),
// below 1e-6 J at dt = 0.5 ms.
double energy_drift(const ArmParams& p, double payload_kg, double release_rad) {
  const int n = p.joint_count();
  JointVector q0(n);
  for (int i = 0; i < n; ++i) q0[i] = i == 0 ? -0.8 : release_rad;
  Plant plant(p, q0, JointVector::Zero(n), payload_kg);
  const double e0 = plant.dynamics().energy(plant.state().q, plant.state().qdot, payload_kg);
  double max_drift = 0.0, max_rate = 0.0;
  const auto steps = static_cast<int>(std::lround(10.0 / p.dt));
  for (int k = 0; k < steps; ++k) {
    plant.step(JointVector::Zero(n));
    const double e = plant.dynamics().energy(plant.state().q, plant.state().qdot, payload_kg);
    max_drift = std::max(max_drift, std::abs(e - e0));
    max_rate = std::max(max_rate, plant.state().qdot.cwiseAbs().maxCoeff());
  }
  std::printf(
      "n = %d, dt = %g s: energy drift over 10 s: %.3e J (E0 = %.3f J, max |q̇| = %.2f "
      "rad/s)\n",
      n, p.dt, max_drift, e0, max_rate);
  EXPECT_GT(max_rate, 3.0);
  return max_drift;
}

ArmParams links(std::vector<double> lengths, std::vector<double> masses) {
  ArmParams p;
  p.link_lengths = std::move(lengths);
  p.link_masses = std::move(masses);
  return p;
}

TEST(PlantTest, EnergyIsConservedForThreeLinks) {
  EXPECT_LE(energy_drift(links({0.5, 0.4, 0.3}, {10, 6, 3}), 2.0, 0.4), 1e-6);
}

TEST(PlantTest, EnergyIsConservedForSixLinksWithDrives) {
  ArmParams p = links({0.40, 0.35, 0.30, 0.25, 0.20, 0.15}, {10, 8, 6, 4, 2, 1});
  p.drive_inertia = {0.2, 0.15, 0.1, 0.05, 0.03, 0.02};
  EXPECT_LE(energy_drift(p, 2.0, 0.1), 1e-6);
}

TEST(PlantTest, EnergyIsConservedForSixLinks) {
  ArmParams p = links({0.40, 0.35, 0.30, 0.25, 0.20, 0.15}, {10, 8, 6, 4, 2, 1});
  EXPECT_LE(energy_drift(p, 2.0, 0.1), 1e-6);
  p.payload_link = 3;
  p.dt = 0.001;
  const double coarse = energy_drift(p, 2.0, 0.1);
  p.dt = 0.0005;
  const double fine = energy_drift(p, 2.0, 0.1);
  EXPECT_LE(fine, 1e-6);
  EXPECT_GE(coarse / fine, 10.0);
}

TEST(PlantTest, Rk4IsFourthOrder) {
  // Global error at t = 0.5 s against a reference at dt/64; halving dt should cut it ~16x.
  const JointVector q0 = vec2(-0.3, 0.9);
  const double dt = 0.004;
  const JointVector reference = swing(dt / 64, 0.5, q0);
  const double e1 = (swing(dt, 0.5, q0) - reference).norm();
  const double e2 = (swing(dt / 2, 0.5, q0) - reference).norm();
  const double ratio = e1 / e2;
  std::printf("RK4 error at dt = %.4f: %.3e, at dt/2: %.3e, ratio %.2f\n", dt, e1, e2, ratio);
  RecordProperty("rk4_convergence_ratio", std::to_string(ratio));
  EXPECT_GT(ratio, 14.0);
  EXPECT_LT(ratio, 18.0);
}

TEST(PlantTest, GravityTorqueHoldsTheArmStillForASecond) {
  Plant plant(ArmParams{}, vec2(-0.77, 0.4), JointVector::Zero(2));
  const JointVector q0 = plant.state().q;
  const JointVector tau = plant.dynamics().gravity_torque(q0, 0.0);
  for (int k = 0; k < 500; ++k) plant.step(tau);
  EXPECT_LT((plant.state().q - q0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(plant.state().qdot.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(plant.state().step, 500u);
  EXPECT_DOUBLE_EQ(plant.time(), 1.0);
}

TEST(PlantTest, PayloadChangeKeepsTheStateAndChangesTheDynamics) {
  Plant light(ArmParams{}, vec2(-1.0, 0.5), vec2(0.2, -0.1));
  for (int k = 0; k < 100; ++k) light.step(vec2(50.0, 10.0));
  Plant heavy = light;
  const PlantState before = heavy.state();
  ASSERT_TRUE(heavy.set_payload(8.0));  // m2: 8 kg -> 16 kg
  EXPECT_EQ(heavy.state().q, before.q);
  EXPECT_EQ(heavy.state().qdot, before.qdot);
  EXPECT_EQ(heavy.state().payload_kg, 8.0);
  light.step(vec2(50.0, 10.0));
  heavy.step(vec2(50.0, 10.0));
  EXPECT_GT((light.state().qdot - heavy.state().qdot).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PlantTest, RejectsAnInvalidPayloadChange) {
  Plant plant(ArmParams{}, vec2(0, 0), vec2(0, 0));
  EXPECT_FALSE(plant.set_payload(-1.0));
  EXPECT_FALSE(plant.set_payload(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(plant.state().payload_kg, 0.0);
}

TEST(PlantTest, RejectsBadConstruction) {
  ArmParams bad;
  bad.link_masses[1] = -8.0;
  EXPECT_THROW(Plant(bad, vec2(0, 0), vec2(0, 0)), ConfigError);
  EXPECT_THROW(Plant(ArmParams{}, JointVector::Zero(3), vec2(0, 0)), ConfigError);
  EXPECT_THROW(Plant(ArmParams{}, vec2(std::nan(""), 0), vec2(0, 0)), ConfigError);
  EXPECT_THROW(Plant(ArmParams{}, vec2(0, 0), vec2(0, 0), -2.0), ConfigError);
}

}  // namespace
}  // namespace armloop::plant
