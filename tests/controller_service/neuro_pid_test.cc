#include "controller_service/neuro_pid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/errors.h"
#include "controller_service/network_inputs.h"
#include "controller_service/pid_gains.h"
#include "controller_service/sliding_mode.h"

namespace armloop::controller {
namespace {

constexpr double kDt = 0.002;

// The preset with the gains every scenario gives it: a triple pole at 20 rad/s on J = 10 kg·m²,
// K0 = (-12000, -160, -300000) (pid_gains_test).
NeuroPidParams with_gains(NeuroPidParams p) {
  p.initial_gains = triple_pole_gains(10.0, 20.0, kDt);
  p.nominal_inertia = 10.0;
  p.dt = kDt;
  return p;
}
NeuroPidParams paper() { return with_gains(NeuroPidParams::paper()); }
NeuroPidParams normalized() { return with_gains(NeuroPidParams::normalized()); }

// A synthetic joint J q̈ = u - m g l cos q (J = 10 kg·m², m g l = 20 N·m), semi-implicit Euler at
// dt, following q_d(t) = 0.5 sin t from rest at q = 0.
struct SyntheticJoint {
  double q = 0.0, qdot = 0.0;
  JointInput input(std::uint64_t k) const {
    JointInput in;
    in.step = k;
    in.q = q;
    in.qdot = qdot;
    in.q_d = 0.5 * std::sin(static_cast<double>(k) * kDt);
    in.q_d_next = 0.5 * std::sin(static_cast<double>(k + 1) * kDt);
    return in;
  }
  void apply(double u) {
    qdot += (u - 20.0 * std::cos(q)) / 10.0 * kDt;
    q += qdot * kDt;
  }
};

// A joint held still at q = 1 rad on its reference: ε = 0, so u = K·0 = 0 and every network input
// is the same at every step; the only thing that changes is the model.
JointInput constant_plant() {
  JointInput in;
  in.q = 1.0;
  in.q_d = 1.0;
  in.q_d_next = 1.0;
  return in;
}

// F = |f^Φ|² + |f^Ψ|²: the hidden activations on the constant plant's inputs.
double hidden_energy(const NeuroPid& np) {
  JointHistory h;
  h.push_measurement(1.0, 0.0);
  h.set_current_u(0.0);
  PhiInput a_phi;
  PsiInput a_psi;
  h.compose(np.scales(), a_phi, a_psi);
  NeuroPid::PhiNet::Hidden f_phi;
  NeuroPid::PsiNet::Hidden f_psi;
  np.predict(a_phi, a_psi, 1.0, 0.0, f_phi, f_psi);
  return f_phi.squaredNorm() + f_psi.squaredNorm();
}

// ---------------------------------------------------------------------------------------------
// Control sensitivity ∂q̂(k+1)/∂u(k), eqs. 9-11.

// Central difference of predict() in u(k): u(k) enters A^Φ[kPhiU0] and A^Ψ[kPsiU0] as u/scales.u,
// so perturb u itself and recompose both arrays (u(k-1) in A^Ψ[kPsiU1] stays).
void expect_sensitivity_matches_finite_difference(const NeuroPidParams& params) {
  const NeuroPid np(params);
  JointHistory h;
  const double q[] = {0.30, 0.31, 0.325}, qdot[] = {0.5, 0.6, 0.7}, u[] = {2.0, 3.0, 3.5};
  for (int k = 0; k < 3; ++k) {
    h.push_measurement(q[k], qdot[k]);
    h.set_current_u(u[k]);
  }
  const auto predict_at = [&](double u_k, double* sensitivity) {
    h.set_current_u(u_k);
    PhiInput a_phi;
    PsiInput a_psi;
    h.compose(np.scales(), a_phi, a_psi);
    NeuroPid::PhiNet::Hidden f_phi;
    NeuroPid::PsiNet::Hidden f_psi;
    const NeuroPid::Prediction p = np.predict(a_phi, a_psi, h.q(0), h.qdot(0), f_phi, f_psi);
    if (sensitivity) *sensitivity = p.sensitivity;
    return p.q_hat_next;
  };
  // u(k) from -120 N·m (K1 ε at ε = 0.01 rad) to +60 N·m. Step: 1e-3 input units (1e-3 N·m in
  // SI, 0.12 N·m normalized, where scales.u = |K1(0)|·0.01 = 120 N·m). In input units the net's
  // curvature scale is 1/|W1| ~ 10, so truncation is ~(1e-3)²·|W1|² ~ 1e-8 relative. Round-off
  // is ε|q̂|/h: ~1e-13 against SI sensitivities of 1e-4..4e-3, but the residual predictor carries
  // q̂ ≈ q = 0.3 while its sensitivity is only ~3e-9 rad/(N·m): ε·0.3/0.12 ≈ 3e-16, i.e. ~1e-7
  // relative (observed <= 5e-8). Tolerance: 1e-6 relative.
  for (double u_k : {-120.0, -3.0, 0.0, 4.5, 60.0}) {
    double analytic = 0.0;
    predict_at(u_k, &analytic);
    const double h_u = 1e-3 * np.scales().u;
    const double fd = (predict_at(u_k + h_u, nullptr) - predict_at(u_k - h_u, nullptr)) / (2 * h_u);
    EXPECT_NE(analytic, 0.0) << "u = " << u_k;
    EXPECT_NEAR(analytic, fd, 1e-6 * std::abs(fd)) << "u = " << u_k << ", " << params.variant;
  }
}

TEST(NeuroPidSensitivityTest, MatchesFiniteDifferenceForThePaperNetworkPredictor) {
  expect_sensitivity_matches_finite_difference(paper());  // q̂ = Φ̂ + Ψ̂, raw SI inputs
}

TEST(NeuroPidSensitivityTest, MatchesFiniteDifferenceForTheNormalizedResidualPredictor) {
  const NeuroPidParams p = normalized();
  ASSERT_EQ(p.predictor, Predictor::kResidual);  // q̂ = q + q̇ dt + output_scale (Φ̂ + Ψ̂)
  expect_sensitivity_matches_finite_difference(p);
}

// ---------------------------------------------------------------------------------------------
// Model learning, eq. 15 (and 17), on the constant plant.
//
// On the constant plant (q = 1, q̇ = 0, u = 0 at every step) the inputs never change, so with the
// hidden layer frozen the activations f are constant and eq. 15's step
//   W2(k+1) = W2(k) + α_m v_δ(S_m(k)) |e(k)| f
// moves the prediction by exactly α_m v_δ(S_m) |e| |f|². Summed over both networks:
//   e(k+1) = e(k) - c v_δ(S_m(k)) |e(k)|,   c = α_m F,  F = |f^Φ|² + |f^Ψ|² <= 2 S1 = 20.
// With e(k) > 0 and S_m(k) > 0, e(k+1) = e(k)(1 - c v) and
//   S_m(k+1) = (e(k+1) - e(k))/T + λ e(k+1) = e(k) [λ - c v (λ + 1/T)].
// So S_m keeps its sign (and e descends monotonically) iff c v (λ + 1/T) < λ.

TEST(NeuroPidLearningTest, OutputLayerRuleDescendsTheModelErrorWithAPerStepSurface) {
  // The paper's α_m = 5e-4, λ_m = 1, δ = 1e-2, with ė per step (T = 1) and the hidden layer frozen
  // (the literal eq. 17 diverges on this problem: see PaperHiddenRuleDivergesAndTheGuardStopsIt).
  // c <= 5e-4·20 = 0.01, so c v (λ + 1) <= 0.02 < λ = 1: S_m > 0 throughout, e(k) strictly
  // decreasing and positive. And |S_m| decreases too: S(k+1) < S(k) iff
  // 2 v_k e(k) > v_{k-1} e(k-1), which holds since e and v change by under 1 % per step.
  NeuroPidParams p = paper();
  p.hidden_rule = HiddenRule::kFrozen;
  p.surface_per_step = true;
  NeuroPid np(p);
  const double c = p.alpha_m * hidden_energy(np);
  ASSERT_LT(c * (p.lambda_m + 1.0), p.lambda_m);

  SlidingSurface s_m(p.lambda_m, 1.0);  // an independent S_m, to check the recursion
  const JointInput in = constant_plant();
  np.step(in);                              // k = 0: no prediction to learn from yet
  double e_prev = np.step(in).model_error;  // k = 1
  const double e_first = e_prev;
  double s_prev = s_m.update(e_prev);
  ASSERT_GT(e_first, 0.5);  // q = 1 against q̂ ~ Σ W2 f with |W2| <= 0.1
  for (int k = 2; k < 2000; ++k) {
    const double e = np.step(in).model_error;
    const double expected = e_prev - c * v_delta(s_prev, p.delta) * std::abs(e_prev);
    ASSERT_NEAR(e, expected, 1e-12) << "k = " << k;  // round-off of Σ W2 f over 20 units
    ASSERT_LT(e, e_prev) << "k = " << k;
    ASSERT_GT(e, 0.0) << "k = " << k;
    const double s = s_m.update(e);
    ASSERT_GT(s, 0.0) << "k = " << k;
    ASSERT_LT(s, s_prev) << "k = " << k;
    e_prev = e;
    s_prev = s;
  }
  // c ≈ 2.4e-3 here and v ≈ 1 while e >> δ: e falls by ~(1 - c)^k at first, then slower once
  // S_m nears δ (v ≈ S/δ). Observed e(1999)/e(1) = 0.015; 0.05 keeps a margin.
  EXPECT_LT(e_prev, 0.05 * e_first);
  EXPECT_EQ(np.guard_events(), 0u);
}

TEST(NeuroPidLearningTest, PerSecondSurfaceAtThePaperConstantsChatters) {
  // The paper preset as printed: ė per second (T = dt = 0.002). The descent condition above,
  // c (λ + 1/dt) < λ, needs c < 2e-3; this network has c = α_m F ≈ 2.4e-3, so S_m flips sign at
  // every step and the update alternately pushes q̂ toward and away from q. What holds: the
  // recursion, the sign flips, and a slow net descent — S_m of opposite sign is smaller, so the
  // smoothed v_δ is smaller on the way back (|v| ≈ 0.95 vs 0.995 at e ≈ 0.9: a net factor of
  // ~1 - 0.04 c per two steps, ~10 % over 2000 steps).
  NeuroPidParams p = paper();
  p.hidden_rule = HiddenRule::kFrozen;
  ASSERT_FALSE(p.surface_per_step);
  NeuroPid np(p);
  const double c = p.alpha_m * hidden_energy(np);
  ASSERT_GT(c * (p.lambda_m + 1.0 / p.dt), p.lambda_m);

  SlidingSurface s_m(p.lambda_m, p.dt);
  const JointInput in = constant_plant();
  np.step(in);
  double e_prev = np.step(in).model_error;
  const double e_first = e_prev;
  double s_prev = s_m.update(e_prev);
  int sign_flips = 0, increases = 0;
  constexpr int kSteps = 2000;
  for (int k = 2; k < kSteps; ++k) {
    const double e = np.step(in).model_error;
    const double expected = e_prev - c * v_delta(s_prev, p.delta) * std::abs(e_prev);
    ASSERT_NEAR(e, expected, 1e-12) << "k = " << k;
    const double s = s_m.update(e);
    if (s * s_prev < 0.0) ++sign_flips;
    if (std::abs(e) > std::abs(e_prev)) ++increases;
    e_prev = e;
    s_prev = s;
  }
  EXPECT_EQ(sign_flips, kSteps - 2);       // every step
  EXPECT_GE(increases, (kSteps - 2) / 2);  // |e| rises on every other step
  EXPECT_LT(e_prev, 0.95 * e_first);       // observed 0.89
  EXPECT_GT(e_prev, 0.5 * e_first);        // but far from the per-step surface's 0.015
}

TEST(NeuroPidLearningTest, PaperHiddenRuleDivergesAndTheGuardStopsIt) {
  // Eq. 17 divides by (e_m W2_l + η)(1 - f_l) f_l. On the constant plant a growing W1 row pushes
  // its unit toward saturation, which shrinks (1 - f) f and enlarges the next step: within ~10
  // steps a unit's f(1 - f) underflows to 0, the update is non-finite, and the guard discards the
  // whole update of that network (W2 included) at every later step. Learning stops with the model
  // error where it was. This asserts that behaviour (not a desirable one): the paper preset's
  // model does not learn on this problem.
  NeuroPid np(paper());
  const JointInput in = constant_plant();
  std::vector<double> e(2000);
  std::vector<std::uint64_t> guards(2000);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const JointOutput out = np.step(in);
    EXPECT_TRUE(std::isfinite(out.u));
    e[k] = out.model_error;
    guards[k] = np.guard_events();
  }
  EXPECT_GT(guards[100], 0u);
  // From k = 1000 on, both networks' updates are discarded at every step: two events per step,
  // and the model error is frozen.
  EXPECT_EQ(guards[1999] - guards[1000], 2u * 999u);
  EXPECT_EQ(e[1999], e[1000]);
  EXPECT_GT(e[1999], 0.8);  // from 0.887 at k = 1: almost nothing learned
}

TEST(NeuroPidLearningTest, NormalizedPresetDescendsTheModelErrorOnTheConstantPlant) {
  // The normalized preset (ė per step, back-propagated hidden rule, residual predictor): the error
  // in network units e = e_m / output_scale starts at -0.118. With T = 1 the output layer alone
  // descends as derived above (c ≈ 2.5e-3); the bounded hidden-layer step adds a term of the same
  // sign, β_m v |e| |a|² Σ_l (W2_l f_l (1 - f_l))², smaller by ~|W2|² ~ 1e-2. Observed: |e_m|
  // strictly decreasing, e_m(1999)/e_m(1) = 0.043.
  NeuroPid np(normalized());
  const JointInput in = constant_plant();
  np.step(in);
  double e_prev = np.step(in).model_error;
  const double e_first = e_prev;
  for (int k = 2; k < 2000; ++k) {
    const double e = np.step(in).model_error;
    ASSERT_LT(std::abs(e), std::abs(e_prev)) << "k = " << k;
    e_prev = e;
  }
  EXPECT_LT(std::abs(e_prev), 0.1 * std::abs(e_first));
  EXPECT_EQ(np.guard_events(), 0u);
}

// ---------------------------------------------------------------------------------------------
// NaN/Inf guard and boundedness.

void expect_non_finite_measurement_is_guarded(const NeuroPidParams& params) {
  NeuroPid np(params), twin(params);
  SyntheticJoint joint;
  double last_u = 0.0;
  std::uint64_t k = 0;
  for (; k < 200; ++k) {
    const JointInput in = joint.input(k);
    last_u = np.step(in).u;
    ASSERT_EQ(twin.step(in).u, last_u);
    joint.apply(last_u);
  }
  const std::uint64_t twin_guards = twin.guard_events();
  ASSERT_EQ(np.guard_events(), twin_guards);
  // A NaN q, an infinite q̇ and a NaN reference: each repeats the last finite torque and counts
  // one guard event.
  JointInput bad = joint.input(k);
  bad.q = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(np.step(bad).u, last_u);
  bad = joint.input(k);
  bad.qdot = std::numeric_limits<double>::infinity();
  EXPECT_EQ(np.step(bad).u, last_u);
  bad = joint.input(k);
  bad.q_d_next = std::numeric_limits<double>::quiet_NaN();
  const JointOutput guarded = np.step(bad);
  EXPECT_EQ(guarded.u, last_u);
  EXPECT_TRUE(std::isfinite(guarded.u));
  EXPECT_EQ(np.guard_events(), twin_guards + 3);
  // ... and leaves every state untouched: from here on it matches the twin that never saw them.
  for (; k < 400; ++k) {
    const JointInput in = joint.input(k);
    const JointOutput a = np.step(in), b = twin.step(in);
    ASSERT_EQ(a.u, b.u) << "k = " << k;
    ASSERT_EQ(a.q_hat_next, b.q_hat_next) << "k = " << k;
    joint.apply(a.u);
  }
  EXPECT_EQ(np.guard_events(), twin.guard_events() + 3);
}

TEST(NeuroPidGuardTest, NonFiniteMeasurementRepeatsTheLastTorquePaper) {
  expect_non_finite_measurement_is_guarded(paper());
}

TEST(NeuroPidGuardTest, NonFiniteMeasurementRepeatsTheLastTorqueNormalized) {
  expect_non_finite_measurement_is_guarded(normalized());
}

// 2000 steps (4 s) of the synthetic joint: u, q̂ and the gains stay finite; |u| stays below
// 1e4 N·m (observed max ~315 N·m: the gravity term plus the first transient).
std::uint64_t expect_finite_over_a_run(const NeuroPidParams& params) {
  NeuroPid np(params);
  SyntheticJoint joint;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const JointOutput out = np.step(joint.input(k));
    EXPECT_TRUE(std::isfinite(out.u)) << "k = " << k;
    EXPECT_LT(std::abs(out.u), 1e4) << "k = " << k;
    EXPECT_TRUE(std::isfinite(out.q_hat_next)) << "k = " << k;
    EXPECT_TRUE(std::isfinite(out.k1) && std::isfinite(out.k2) && std::isfinite(out.k3));
    if (::testing::Test::HasFailure()) break;
    joint.apply(out.u);
  }
  EXPECT_TRUE(std::isfinite(joint.q) && std::isfinite(joint.qdot));
  EXPECT_TRUE(np.learned().phi.all_finite() && np.learned().psi.all_finite());
  return np.guard_events();
}

TEST(NeuroPidGuardTest, OutputsStayFiniteOverARunPaper) {
  // The literal eq. 17 trips the guard here too (the hidden-layer updates go non-finite and are
  // discarded); the outputs stay finite regardless.
  const std::uint64_t guards = expect_finite_over_a_run(paper());
  RecordProperty("guard_events", std::to_string(guards));
}

TEST(NeuroPidGuardTest, OutputsStayFiniteOverARunNormalized) {
  EXPECT_EQ(expect_finite_over_a_run(normalized()), 0u);
}

// ---------------------------------------------------------------------------------------------
// Gain adaptation, eq. 16.

TEST(NeuroPidGainTest, GainsBeyondTheFreeBandLeakBackToIt) {
  // The normalized preset's switching σ-modification: on the step reference above, the
  // adaptation drives θ beyond M0 = 1; held still on its reference afterwards (ε = 0, so what the
  // adaptation still does comes from the error sum only), every θ_s ends within 2 % of M0 or
  // inside it, whatever it was. The same run without leakage keeps a gain at 4 K0.
  NeuroPidParams p = normalized();
  ASSERT_EQ(p.gain_leak_time_s, 1.0);
  ASSERT_EQ(p.gain_leak_free, 1.0);
  p.stop_rule = StopRule::kNever;
  NeuroPid np(p);
  SyntheticJoint joint;
  double theta_peak = 0.0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    JointInput in = joint.input(k);
    in.q_d = k < 500 ? 0.5 : -0.5;
    in.q_d_next = k + 1 < 500 ? 0.5 : -0.5;
    joint.apply(np.step(in).u);
    theta_peak = std::max(theta_peak, np.learned().theta.maxCoeff());
  }
  ASSERT_GT(theta_peak, 1.5);  // the adaptation went beyond the free band
  // Without leakage the same run keeps its gains at the bound (the previous test's).
  for (std::uint64_t k = 0; k < 5000; ++k) np.step(constant_plant());  // 10 s on the reference
  EXPECT_LE(np.learned().theta.cwiseAbs().maxCoeff(), 1.02);
  p.gain_leak_time_s = 0.0;
  NeuroPid unleaked(p);
  SyntheticJoint twin;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    JointInput in = twin.input(k);
    in.q_d = k < 500 ? 0.5 : -0.5;
    in.q_d_next = k + 1 < 500 ? 0.5 : -0.5;
    twin.apply(unleaked.step(in).u);
  }
  for (std::uint64_t k = 0; k < 5000; ++k) unleaked.step(constant_plant());
  EXPECT_EQ(unleaked.learned().theta.maxCoeff(), p.theta_max);
  EXPECT_EQ(np.guard_events(), 0u);
}

TEST(NeuroPidGainTest, GainsWithinTheFreeBandAreNotTouchedByTheLeakage) {
  // The same adaptation with and without the leakage, on a reference gentle enough that every
  // θ_s stays within M0 = 1: the gains agree bit for bit at every step (the leakage acts only
  // beyond the band), and they did adapt.
  NeuroPidParams p = normalized();
  p.stop_rule = StopRule::kNever;
  NeuroPidParams unleaked_p = p;
  unleaked_p.gain_leak_time_s = 0.0;
  NeuroPid leaked(p), unleaked(unleaked_p);
  SyntheticJoint a, b;
  double theta_max = 0.0;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    JointInput in_a = a.input(k), in_b = b.input(k);
    const double t = static_cast<double>(k) * p.dt, t_next = t + p.dt;
    in_a.q_d = in_b.q_d = 0.3 * std::sin(2.0 * t);
    in_a.q_d_next = in_b.q_d_next = 0.3 * std::sin(2.0 * t_next);
    a.apply(leaked.step(in_a).u);
    b.apply(unleaked.step(in_b).u);
    ASSERT_EQ(leaked.learned().theta, unleaked.learned().theta) << "step " << k;
    ASSERT_EQ(leaked.learned().gains, unleaked.learned().gains) << "step " << k;
    theta_max = std::max(theta_max, leaked.learned().theta.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(theta_max, 0.2);               // it adapted: up to 0.28 here
  EXPECT_LE(theta_max, p.gain_leak_free);  // within the band throughout
}

TEST(NeuroPidGainTest, RelativeGainsStayWithinTheProjectionBounds) {
  // Descent sign, relative gains K = K0 ⊙ (1 + θ), adapting at every step (stop rule never) on
  // ±0.5 rad reference steps: θ is driven into both bounds (the projection must act) and never
  // leaves [theta_min, theta_max] = [-0.5, 3].
  NeuroPidParams p = normalized();
  ASSERT_EQ(p.gain_sign, GainSign::kDescent);
  ASSERT_EQ(p.gain_form, GainForm::kRelative);
  p.stop_rule = StopRule::kNever;
  p.gain_leak_time_s = 0.0;  // the projection alone (the leakage is the next test's)
  NeuroPid np(p);
  SyntheticJoint joint;
  bool hit_min = false, hit_max = false;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    JointInput in = joint.input(k);
    in.q_d = k < 500 ? 0.5 : -0.5;
    in.q_d_next = k + 1 < 500 ? 0.5 : -0.5;
    const JointOutput out = np.step(in);
    const Eigen::Vector3d& theta = np.learned().theta;
    ASSERT_GE(theta.minCoeff(), p.theta_min) << "k = " << k;
    ASSERT_LE(theta.maxCoeff(), p.theta_max) << "k = " << k;
    // The gains are K0 ⊙ (1 + θ) (1e-9 relative: one multiplication's round-off).
    const PidGains expected = p.initial_gains.cwiseProduct((1.0 + theta.array()).matrix());
    ASSERT_LT((np.learned().gains - expected).cwiseAbs().maxCoeff(),
              1e-9 * p.initial_gains.cwiseAbs().maxCoeff());
    hit_min = hit_min || theta.minCoeff() == p.theta_min;
    hit_max = hit_max || theta.maxCoeff() == p.theta_max;
    joint.apply(out.u);
  }
  EXPECT_TRUE(hit_min);
  EXPECT_TRUE(hit_max);
  EXPECT_EQ(np.guard_events(), 0u);
}

TEST(NeuroPidStopRuleTest, BandRuleKeepsTheGainsStillWhileThePredictedErrorIsLarge) {
  // The normalized preset's rule (kBand): no adaptation while |q_d(k+1) - q̂(k+1)| > 0.01 rad,
  // adaptation again once the joint is within the band. A 0.3 rad reference offset, closed on the
  // synthetic joint: the flag is off (and the gains unchanged) for as long as the predicted error
  // exceeds the band, and on again within it.
  NeuroPidParams p = normalized();
  ASSERT_EQ(p.stop_rule, StopRule::kBand);
  NeuroPid np(p);
  SyntheticJoint joint;
  int outside = 0, inside_active = 0;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    JointInput in = joint.input(k);
    in.q_d += 0.3;
    in.q_d_next += 0.3;
    const PidGains before = np.learned().gains;
    const JointOutput out = np.step(in);
    const double predicted_error = in.q_d_next - out.q_hat_next;
    if (k > 0 && std::abs(predicted_error) > p.stop_model_band) {
      ++outside;
      ASSERT_FALSE(out.adaptation_active) << "k = " << k;
      ASSERT_EQ(np.learned().gains, before) << "k = " << k;
    } else if (out.adaptation_active) {
      ++inside_active;
    }
    joint.apply(out.u);
  }
  EXPECT_GT(outside, 10);         // the offset is seen ...
  EXPECT_GT(inside_active, 100);  // ... and adaptation resumes once inside the band
}

// ---------------------------------------------------------------------------------------------
// Determinism and construction.

// Equal, or both NaN (k = 0 has no model error).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void expect_deterministic(const NeuroPidParams& params) {
  NeuroPid a(params), b(params);
  SyntheticJoint ja, jb;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const JointOutput oa = a.step(ja.input(k));
    const JointOutput ob = b.step(jb.input(k));
    ASSERT_EQ(oa.u, ob.u) << "k = " << k;
    ASSERT_TRUE(same(oa.q_hat_next, ob.q_hat_next)) << "k = " << k;
    ASSERT_TRUE(same(oa.model_error, ob.model_error)) << "k = " << k;
    ASSERT_TRUE(same(oa.command_error, ob.command_error)) << "k = " << k;
    ASSERT_EQ(oa.k1, ob.k1);
    ASSERT_EQ(oa.k2, ob.k2);
    ASSERT_EQ(oa.k3, ob.k3);
    ASSERT_EQ(oa.adaptation_active, ob.adaptation_active);
    ja.apply(oa.u);
    jb.apply(ob.u);
  }
  EXPECT_EQ(a.learned().phi.w1, b.learned().phi.w1);
  EXPECT_EQ(a.learned().psi.w2, b.learned().psi.w2);
  EXPECT_EQ(a.guard_events(), b.guard_events());
}

TEST(NeuroPidTest, IsDeterministicPaper) { expect_deterministic(paper()); }
TEST(NeuroPidTest, IsDeterministicNormalized) { expect_deterministic(normalized()); }

TEST(NeuroPidTest, SeedSelectsTheInitialWeights) {
  NeuroPidParams p = paper();
  const NeuroPid a(p);
  p.seed = 2;
  const NeuroPid b(p);
  EXPECT_NE(a.learned().phi.w1, b.learned().phi.w1);
  EXPECT_LE(a.learned().phi.w1.cwiseAbs().maxCoeff(), p.init_weight_scale);
  EXPECT_EQ(a.learned().gains, p.initial_gains);
}

TEST(NeuroPidTest, NameAndValidation) {
  EXPECT_EQ(NeuroPid(paper()).name(), "neuro_pid/paper");
  EXPECT_EQ(NeuroPid(normalized()).name(), "neuro_pid/normalized");
  NeuroPidParams bad = paper();
  bad.dt = -1.0;
  EXPECT_THROW(NeuroPid{bad}, ConfigError);
}

}  // namespace
}  // namespace armloop::controller
