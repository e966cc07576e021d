#include "controller_service/computed_torque.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::controller {
namespace {

JointVector vec2(double a, double b) {
  JointVector v(2);
  v << a, b;
  return v;
}

// The arm exactly on a moving reference: q = q_d, q̇ = q̇_d, with a reference acceleration.
ArmSignals on_reference() {
  ArmSignals s;
  s.q = vec2(-1.2, 0.7);
  s.qdot = vec2(0.4, -0.9);
  s.q_d = s.q;
  s.qdot_d = s.qdot;
  s.qddot_d = vec2(1.5, -2.0);
  return s;
}

JointInput input_for(const ArmSignals& s, int joint) {
  JointInput in;
  in.q = s.q[joint];
  in.qdot = s.qdot[joint];
  in.q_d = s.q_d[joint];
  in.q_d_next = s.q_d[joint];
  in.arm = &s;
  return in;
}

TEST(ComputedTorqueTest, OnTheReferenceGivesTheInverseDynamics) {
  // e = ė = 0, so v = q̈_d and τ = M̂ q̈_d + Ĉ q̇ + Ĝ: the nominal model's inverse dynamics. The
  // controller computes exactly that expression; 1e-9 N·m allows only re-association round-off.
  const plant::ArmParams arm;
  const plant::ArmDynamics model(arm);
  const ArmSignals s = on_reference();
  for (double payload : {0.0, 8.0}) {
    const JointVector tau = model.inverse_dynamics(s.q, s.qdot, s.qddot_d, payload);
    for (int j = 0; j < 2; ++j) {
      ComputedTorque ct(arm, j, /*omega=*/20.0, payload);
      const JointOutput out = ct.step(input_for(s, j));
      EXPECT_NEAR(out.u, tau[j], 1e-9) << "joint " << j << ", payload " << payload;
      EXPECT_EQ(ct.guard_events(), 0u);
    }
  }
}

TEST(ComputedTorqueTest, TrackingErrorAddsThePdCorrectionThroughTheMassMatrix) {
  // e = q - q_d, ė = q̇ - q̇_d; v = q̈_d - 2ω ė - ω² e; τ = inverse dynamics at q̈ = v.
  const plant::ArmParams arm;
  const plant::ArmDynamics model(arm);
  ArmSignals s = on_reference();
  s.q_d = s.q - vec2(0.01, -0.02);
  s.qdot_d = s.qdot - vec2(0.1, 0.05);
  const double omega = 20.0;
  const JointVector v =
      s.qddot_d - 2.0 * omega * (s.qdot - s.qdot_d) - omega * omega * (s.q - s.q_d);
  const JointVector tau = model.inverse_dynamics(s.q, s.qdot, v, 0.0);
  for (int j = 0; j < 2; ++j) {
    ComputedTorque ct(arm, j, omega, 0.0);
    EXPECT_NEAR(ct.step(input_for(s, j)).u, tau[j], 1e-9) << "joint " << j;
  }
}

TEST(ComputedTorqueTest, NullArmTriggersTheGuard) {
  const plant::ArmParams arm;
  ComputedTorque ct(arm, 0, 20.0, 0.0);
  const ArmSignals s = on_reference();
  const double u0 = ct.step(input_for(s, 0)).u;
  JointInput blind = input_for(s, 0);
  blind.arm = nullptr;
  const JointOutput out = ct.step(blind);
  EXPECT_EQ(out.u, u0);  // the last torque
  EXPECT_EQ(ct.guard_events(), 1u);
  // A non-finite arm state is guarded the same way.
  ArmSignals bad = s;
  bad.qdot[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ct.step(input_for(bad, 0)).u, u0);
  EXPECT_EQ(ct.guard_events(), 2u);
}

TEST(ComputedTorqueTest, RejectsBadParameters) {
  const plant::ArmParams arm;
  EXPECT_THROW(ComputedTorque(arm, 2, 20.0, 0.0), ConfigError);  // two-link arm: joints 0, 1
  EXPECT_THROW(ComputedTorque(arm, -1, 20.0, 0.0), ConfigError);
  EXPECT_THROW(ComputedTorque(arm, 0, 0.0, 0.0), ConfigError);
  EXPECT_THROW(ComputedTorque(arm, 0, std::nan(""), 0.0), ConfigError);
  EXPECT_THROW(ComputedTorque(arm, 0, 20.0, -1.0), ConfigError);
}

}  // namespace
}  // namespace armloop::controller
