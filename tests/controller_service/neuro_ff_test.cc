#include "controller_service/neuro_ff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/errors.h"
#include "controller_service/fixed_pid.h"
#include "controller_service/pid_gains.h"

namespace armloop::controller {
namespace {

constexpr double kDt = 0.002;
constexpr double kNominalJ = 2.0;

NeuroFfParams params(double omega = 10.0) {
  NeuroFfParams p;
  p.gains = triple_pole_gains(kNominalJ, omega, kDt);
  p.nominal_inertia = kNominalJ;
  p.dt = kDt;
  p.joint = 1;
  p.joint_count = 2;
  return p;
}

// Joint 2 (index 1) of a two-joint arm at step k: its measured state and every joint's reference.
struct Signals {
  ArmSignals arm;
  Signals() {
    arm.q = JointVector::Zero(2);
    arm.qdot = JointVector::Zero(2);
    arm.q_d = JointVector::Zero(2);
    arm.qdot_d = JointVector::Zero(2);
    arm.qddot_d = JointVector::Zero(2);
  }
  JointInput input(std::uint64_t k, double q, double qdot, double q_d_next) {
    JointInput in;
    in.step = k;
    in.q = q;
    in.qdot = qdot;
    in.q_d = arm.q_d[1];
    in.q_d_next = q_d_next;
    in.arm = &arm;
    return in;
  }
};

// Joint 2 near a 3 rad/s sinusoid (a small wiggle off it), joint 1 still: step k of `c`.
JointOutput drive_sine(JointController& c, Signals& s, std::uint64_t k) {
  const double t = static_cast<double>(k) * kDt;
  s.arm.q_d << 0.0, std::sin(3 * t);
  s.arm.qdot_d << 0.0, 3 * std::cos(3 * t);
  s.arm.qddot_d << 0.0, -9 * std::sin(3 * t);
  return c.step(s.input(k, std::sin(3 * t) + 0.002 * std::cos(5 * t), 3 * std::cos(3 * t),
                        std::sin(3 * (t + kDt))));
}

std::vector<double> state_of(const JointController& c) {
  std::vector<double> s(c.state_size());
  c.save_state(s.data());
  return s;
}

// Before it has learned anything (f = 0, g = 1) the feed-forward is the nominal inertia times the
// reference acceleration: on the reference (ε = 0) the whole torque.
TEST(NeuroFfTest, ItsFirstTorqueOnTheReferenceIsTheNominalInertiaTimesTheAcceleration) {
  NeuroFf c(params());
  Signals s;
  s.arm.q_d << 0.1, -0.4;
  s.arm.qdot_d << 0.2, 0.5;
  s.arm.qddot_d << -1.0, 3.0;
  const JointOutput out = c.step(s.input(0, -0.4, 0.5, -0.399));
  EXPECT_DOUBLE_EQ(out.u, kNominalJ * 3.0);
  EXPECT_DOUBLE_EQ(out.model_sensitivity, 0.5 * kDt * kDt / kNominalJ);
  EXPECT_NEAR(out.q_hat_next, -0.4 + 0.5 * kDt + 0.5 * kDt * kDt * 3.0, 1e-15);
  EXPECT_EQ(c.name(), "neuro_ff");
}

// Decentralized: what the other joints measure never reaches the controller (only their
// references, which every joint knows from the scenario).
TEST(NeuroFfTest, TheOtherJointsMeasuredStateChangesNothing) {
  NeuroFf a(params()), b(params());
  Signals sa, sb;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const double t = static_cast<double>(k) * kDt;
    for (Signals* s : {&sa, &sb}) {
      s->arm.q_d << std::sin(t), std::cos(t);
      s->arm.qdot_d << std::cos(t), -std::sin(t);
      s->arm.qddot_d << -std::sin(t), -std::cos(t);
    }
    sb.arm.q[0] = 1e3 * static_cast<double>(k);  // nonsense in the other joint's state
    sb.arm.qdot[0] = std::numeric_limits<double>::quiet_NaN();
    const double q = std::cos(t) + 0.01 * std::sin(7 * t);
    const JointOutput oa = a.step(sa.input(k, q, -std::sin(t), std::cos(t + kDt)));
    const JointOutput ob = b.step(sb.input(k, q, -std::sin(t), std::cos(t + kDt)));
    ASSERT_EQ(oa.u, ob.u) << k;
    ASSERT_EQ(oa.q_hat_next, ob.q_hat_next) << k;
  }
  EXPECT_EQ(state_of(a), state_of(b));
}

TEST(NeuroFfTest, ANonFiniteMeasurementRepeatsTheLastTorqueAndChangesNoState) {
  NeuroFf c(params());
  Signals s;
  s.arm.qddot_d << 0.0, 2.0;
  const double u0 = c.step(s.input(0, 0.01, 0.0, 0.0)).u;
  const std::vector<double> before = state_of(c);
  const JointOutput out = c.step(s.input(1, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_EQ(out.u, u0);
  EXPECT_EQ(c.guard_events(), 1u);
  std::vector<double> after = state_of(c);
  after.back() = before.back();  // the guard counter, the state's last field
  EXPECT_EQ(after, before);
  s.arm.qddot_d[1] = std::numeric_limits<double>::infinity();  // a bad reference too
  EXPECT_EQ(c.step(s.input(2, 0.01, 0.0, 0.0)).u, u0);
  EXPECT_EQ(c.guard_events(), 2u);
}

TEST(NeuroFfTest, ItsTorqueStaysWithinTheLimit) {
  NeuroFfParams p = params();
  p.torque_limit = 50.0;
  NeuroFf c(p);
  Signals s;
  s.arm.qddot_d << 0.0, 1e4;  // feed-forward alone: 2e4 N·m
  for (std::uint64_t k = 0; k < 10; ++k) {
    const double u = c.step(s.input(k, 1.0, 0.0, 0.0)).u;  // and a large error
    EXPECT_LE(std::abs(u), 50.0) << k;
  }
}

// A checkpoint restores the whole state: the copy then answers bit for bit as the original.
TEST(NeuroFfTest, ACheckpointResumesBitForBit) {
  NeuroFf a(params());
  Signals s;
  const auto drive = [&](JointController& c, std::uint64_t k) { return drive_sine(c, s, k); };
  for (std::uint64_t k = 0; k < 300; ++k) drive(a, k);
  NeuroFf b(params());
  const std::vector<double> snap = state_of(a);
  ASSERT_TRUE(b.restore_state(snap.data(), snap.size()));
  for (std::uint64_t k = 300; k < 400; ++k) ASSERT_EQ(drive(a, k).u, drive(b, k).u) << k;
  std::vector<double> bad = snap;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(b.restore_state(bad.data(), bad.size()));
  EXPECT_FALSE(b.restore_state(snap.data(), snap.size() - 1));
}

// The point of the variant, on one joint it does not know: twice the nominal inertia, gravity
// (m g l cos q) and viscous friction. Tracking a sinusoid, the learned model's feed-forward
// leaves far less error than the same PID alone, and the input gain moves toward J/J_true = 0.5.
TEST(NeuroFfTest, OnAJointHeavierThanNominalWithGravityItTracksFarBetterThanThePidAlone) {
  const double j_true = 2.0 * kNominalJ, mgl = 30.0, friction = 2.0;
  const auto rms_after = [&](JointController& c, const NeuroFf* ff, double* gain) {
    Signals s;
    double q = 0.0, qdot = 1.5;  // on the reference at t = 0
    double sum = 0.0;
    int count = 0;
    const int steps = 5000;  // 10 s
    for (int k = 0; k < steps; ++k) {
      const double t = k * kDt;
      s.arm.q_d << 0.0, std::sin(1.5 * t);
      s.arm.qdot_d << 0.0, 1.5 * std::cos(1.5 * t);
      s.arm.qddot_d << 0.0, -2.25 * std::sin(1.5 * t);
      const double u =
          c.step(s.input(static_cast<std::uint64_t>(k), q, qdot, std::sin(1.5 * (t + kDt)))).u;
      // Semi-implicit Euler in 20 substeps: the joint's own dynamics, u held over the step.
      for (int i = 0; i < 20; ++i) {
        const double a = (u - mgl * std::cos(q) - friction * qdot) / j_true;
        qdot += a * kDt / 20;
        q += qdot * kDt / 20;
      }
      if (k >= steps / 2) {
        const double e = q - std::sin(1.5 * (t + kDt));
        sum += e * e;
        ++count;
      }
    }
    if (ff != nullptr) *gain = ff->model().gain();
    return std::sqrt(sum / count);
  };
  FixedPid pid(params().gains);
  NeuroFf ff(params());
  double gain = 0.0;
  const double rms_pid = rms_after(pid, nullptr, nullptr);
  const double rms_ff = rms_after(ff, &ff, &gain);
  EXPECT_LT(rms_ff, 0.2 * rms_pid) << rms_pid << " vs " << rms_ff;
  // g moves from 1 toward J/J_true = 0.5, slowly: the drift absorbs much of the difference while
  // the regressor u is nearly a function of the state (0.83 after 10 s).
  EXPECT_LT(gain, 0.9) << gain;
  EXPECT_GT(gain, 0.5) << gain;
  EXPECT_EQ(ff.guard_events(), 0u);
}

// With adaptive feedback the normalized neuro-PID's u replaces the fixed PID's: its gains move,
// and its whole state (weights, gains, delay lines) is inside neuro_ff's, so that a checkpoint
// resumes both bit for bit.
TEST(NeuroFfTest, AdaptiveFeedbackAdaptsTheGainsAndResumesBitForBit) {
  NeuroFfParams p = params();
  p.adaptive_feedback = true;
  NeuroFf a(p);
  EXPECT_EQ(a.name(), "neuro_ff/adaptive");
  NeuroPidParams inner = NeuroPidParams::normalized();
  inner.initial_gains = p.gains;
  inner.nominal_inertia = p.nominal_inertia;
  EXPECT_EQ(a.state_size(), NeuroFf(params()).state_size() + NeuroPid(inner).state_size());
  Signals s;
  JointOutput last;
  const auto drive = [&](JointController& c, std::uint64_t k) { return drive_sine(c, s, k); };
  for (std::uint64_t k = 0; k < 300; ++k) last = drive(a, k);
  EXPECT_NE(last.k1, p.gains[0]);  // adapted
  NeuroFf b(p);
  const std::vector<double> snap = state_of(a);
  ASSERT_TRUE(b.restore_state(snap.data(), snap.size()));
  for (std::uint64_t k = 300; k < 400; ++k) {
    const JointOutput oa = drive(a, k), ob = drive(b, k);
    ASSERT_EQ(oa.u, ob.u) << k;
    ASSERT_EQ(oa.k1, ob.k1) << k;
  }
}

// The model learns only from a transition of one step: after a skipped state (a free run's lost
// sample) or a refused measurement, the next state is not differenced with an older one.
TEST(NeuroFfTest, ASkippedStateIsNotLearnedFrom) {
  NeuroFf a(params()), b(params());
  Signals s;
  for (std::uint64_t k = 0; k < 100; ++k) {
    drive_sine(a, s, k);
    drive_sine(b, s, k);
  }
  ASSERT_EQ(state_of(a), state_of(b));
  const JointOutput gap = drive_sine(a, s, 101);  // state 100 never came
  EXPECT_TRUE(std::isnan(gap.model_error));
  b.step(s.input(100, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));  // refused
  const JointOutput after_guard = drive_sine(b, s, 101);
  EXPECT_TRUE(std::isnan(after_guard.model_error));
  // Neither learned across the gap: their models are the one of step 99.
  NeuroFf c(params());
  for (std::uint64_t k = 0; k < 100; ++k) drive_sine(c, s, k);
  EXPECT_EQ(a.model().output_weights(), c.model().output_weights());
  EXPECT_EQ(b.model().output_weights(), c.model().output_weights());
  EXPECT_FALSE(std::isnan(drive_sine(a, s, 102).model_error));  // and learn again after
}

TEST(NeuroFfTest, RefusesBadParameters) {
  NeuroFfParams p = params();
  p.mu_output = 2.0;
  EXPECT_THROW(NeuroFf{p}, ConfigError);
  p = params();
  p.joint = 2;
  EXPECT_THROW(NeuroFf{p}, ConfigError);
  p = params();
  p.gain_min = 0.0;
  EXPECT_THROW(NeuroFf{p}, ConfigError);
}

}  // namespace
}  // namespace armloop::controller
