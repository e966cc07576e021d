// The load-time stability check's linear model against the plant itself: the growth rate of a
// simulated closed loop (the RK4 plant and the PID law the controllers run, none of the check's
// code) is the spectral radius the check computes, on one link and on the coupled two-link arm;
// and the inertias it tabulates are the two-link arm's closed forms.
#include "supervisor/loop_stability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/errors.h"
#include "controller_service/pid_law.h"
#include "plant_service/plant.h"

namespace armloop::supervisor {
namespace {

using controller::PidGains;
using controller::PidLaw;

plant::ArmParams one_link(double gravity) {
  plant::ArmParams arm;
  arm.link_lengths = {0.5};
  arm.link_masses = {10.0};  // J = m l² = 2.5 kg·m²
  arm.gravity = gravity;
  return arm;
}

contract::Reference still(std::vector<double> q) {
  std::vector<contract::Sinusoid> s;
  for (const double v : q) s.push_back({v, 0.0, 1.0, 0.0});
  return contract::Reference(std::move(s));
}

// Per-step growth of the closed loop simulated from a 1 mrad offset, until `steps` or until the
// error leaves the linear range (0.1 rad), over the run's second half (the dominant mode alone):
// a least-squares line through log |ε| at its local maxima (an oscillating mode's peaks), or the
// ratio of the half's ends when |ε| has fewer than three (a real mode, or a fast divergence).
double simulated_growth(const plant::ArmParams& arm, const contract::Reference& ref,
                        const std::vector<PidGains>& gains, int steps) {
  const int n = arm.joint_count();
  JointVector q_d(n), q0(n);
  ref.position(0.0, q_d);
  q0 = q_d;
  q0[0] += 1e-3;
  plant::Plant p(arm, q0, JointVector::Zero(n));
  std::vector<PidLaw> laws(static_cast<std::size_t>(n));
  std::vector<double> envelope;
  JointVector u(n);
  // Around the gravity torque that holds the reference pose (the check's linearization point),
  // so that only the deviation is the PID's.
  const JointVector hold = p.dynamics().gravity_torque(q_d, 0.0);
  for (int k = 0; k < steps; ++k) {
    double e_max = 0.0;
    for (int j = 0; j < n; ++j) {
      const double e = p.state().q[j] - q_d[j];
      PidLaw& law = laws[static_cast<std::size_t>(j)];
      law.advance(e);
      u[j] = hold[j] + gains[static_cast<std::size_t>(j)].dot(law.regressor());
      e_max = std::max(e_max, std::abs(e));
    }
    envelope.push_back(e_max);
    if (e_max > 0.1) break;
    p.step(u);
  }
  const int len = static_cast<int>(envelope.size());
  const int from = len / 2;
  std::vector<std::pair<double, double>> peaks;  // (k, log |ε|)
  for (int k = std::max(from, 1); k + 1 < len; ++k) {
    if (envelope[k] > envelope[k - 1] && envelope[k] >= envelope[k + 1]) {
      peaks.emplace_back(k, std::log(envelope[k]));
    }
  }
  if (peaks.size() < 3) {
    return std::pow(envelope[len - 1] / envelope[from], 1.0 / (len - 1 - from));
  }
  double mk = 0, ml = 0;
  for (const auto& [k, l] : peaks) mk += k, ml += l;
  mk /= static_cast<double>(peaks.size());
  ml /= static_cast<double>(peaks.size());
  double skl = 0, skk = 0;
  for (const auto& [k, l] : peaks) skl += (k - mk) * (l - ml), skk += (k - mk) * (k - mk);
  return std::exp(skl / skk);
}

TEST(LoopStability, TheSpectralRadiusIsTheSimulatedLoopsGrowth) {
  const plant::ArmParams arm = one_link(0.0);
  const contract::Reference ref = still({0.3});
  const LoopStability loops(arm, ref, 1.0, {0.0}, 0.5);
  const double j = 2.5, dt = arm.dt;
  // Continuous poles, on the true inertia, at -5 ± 30j and -20 rad/s: (s + 20)(s² + 10 s + 925).
  const auto design = [&](double on, double integral) {
    const double jd = on * j;
    return PidGains(-jd * 1125.0, -integral * jd * 18500.0 * dt, -jd * 30.0 / dt);
  };
  struct Case {
    double on, integral, tolerance;  // of the per-step log growth
  };
  // Measured: log growth per step within 1e-4 of log radius (stable cases), 1.5e-3 (40 J).
  for (const Case& c : {Case{1.0, 1.0, 2e-4},       // designed on the true inertia: stable
                        Case{0.5, 1.0, 2e-4},       // on half: Ki J > Kp Kd (Routh), unstable
                        Case{1.0, 0.0, 2e-4},       // PD only: its sum is no state of the loop
                        Case{8.0, 1.0, 2e-4},       // on 8 J: stiffer, still stable at this dt
                        Case{40.0, 1.0, 0.005}}) {  // on 40 J: beyond what dt allows
    const PidGains g = design(c.on, c.integral);
    const LoopStabilityResult r = loops.check({g});
    const double measured = simulated_growth(arm, ref, {g}, 600);
    EXPECT_NEAR(std::log(measured), std::log(r.spectral_radius), c.tolerance)
        << "designed on " << c.on << " J: radius " << r.spectral_radius << ", simulated "
        << measured;
    EXPECT_EQ(r.stable(), measured < 1.0) << c.on;
  }
}

TEST(LoopStability, TheCoupledTwoLinkArmsRadiusIsItsSimulatedGrowth) {
  // The paper's arm (section V: l = 0.5 m, 10 and 8 kg) at rest under gravity: the joints are
  // coupled through M's off-diagonal and gravity's cross terms, so no joint's loop is alone.
  plant::ArmParams arm;
  arm.link_lengths = {0.5, 0.5};
  arm.link_masses = {10.0, 8.0};
  arm.gravity = 9.81;
  const contract::Reference ref = still({-1.0, 0.8});
  const LoopStability loops(arm, ref, 1.0, {0.0}, 0.5);
  const double dt = arm.dt;
  // Each joint's PID placed on (scale ×) its M_jj at the pose, for the one-link test's distinct
  // poles, -5 ± 30j and -20 rad/s (a repeated pole's k·λ^k would bias the simulated growth).
  const auto design = [&](double jd) {
    return PidGains(-jd * 1125.0, -jd * 18500.0 * dt, -jd * 30.0 / dt);
  };
  struct Case {
    double on, tolerance;  // design inertia's scale of M_jj; of the log growth per step
  };
  for (const Case& c : {Case{1.0, 2e-4},      // on M_jj: stable, the coupling shifts the poles
                        Case{0.5, 2e-4},      // on half: unstable
                        Case{8.0, 0.005}}) {  // on 8 M_jj: unstable here (M_jj is 2.6x
                                              // the effective inertia): beyond what dt allows
    std::vector<PidGains> g;
    for (int j = 0; j < 2; ++j) {
      g.push_back(design(c.on * loops.inertia()[static_cast<std::size_t>(j)].diagonal_max));
    }
    const LoopStabilityResult r = loops.check(g);
    const double measured = simulated_growth(arm, ref, g, 600);
    EXPECT_NEAR(std::log(measured), std::log(r.spectral_radius), c.tolerance)
        << "on " << c.on << " M_jj: radius " << r.spectral_radius << ", simulated " << measured;
    EXPECT_EQ(r.stable(), measured < 1.0) << c.on;
  }
}

TEST(LoopStability, GravityPushingALinkUpIsInTheModel) {
  // Upright (q = π/2): gravity's stiffness is -m g l = -49 N·m/rad; a proportional gain below
  // that cannot hold the link; above, it can (derivative gain alike).
  const plant::ArmParams arm = one_link(9.81);
  const contract::Reference ref = still({M_PI / 2});
  const LoopStability loops(arm, ref, 1.0, {0.0}, 0.5);
  EXPECT_NEAR(loops.inertia()[0].gravity_stiffness_min, -49.05, 1e-4);
  const double dt = arm.dt;
  const PidGains weak(-30.0, 0.0, -2.5 * 10.0 / dt);
  const PidGains firm(-80.0, 0.0, -2.5 * 10.0 / dt);
  EXPECT_FALSE(loops.check({weak}).stable());
  EXPECT_TRUE(loops.check({firm}).stable());
  EXPECT_GT(simulated_growth(arm, ref, {weak}, 600), 1.0);
  EXPECT_LT(simulated_growth(arm, ref, {firm}, 600), 1.0);
}

TEST(LoopStability, InertiasAreTheTwoLinkArmsClosedForms) {
  plant::ArmParams arm;  // the paper's: l = 0.5, 0.5 m; m = 10, 8 kg
  const double q2 = 0.7, payload = 3.0;
  const LoopStability loops(arm, still({-0.4, q2}), 1.0, {payload}, 0.5);
  const double m1 = 10.0, m2 = 8.0 + payload, l = 0.5;
  const double m11 = (m1 + m2) * l * l + m2 * l * l + 2 * m2 * l * l * std::cos(q2);
  const double m22 = m2 * l * l;
  const double m12 = m2 * l * l + m2 * l * l * std::cos(q2);
  const double det = m11 * m22 - m12 * m12;
  const JointInertiaRange& j1 = loops.inertia()[0];
  const JointInertiaRange& j2 = loops.inertia()[1];
  EXPECT_NEAR(j1.diagonal_min, m11, 1e-12);
  EXPECT_NEAR(j1.diagonal_max, m11, 1e-12);
  EXPECT_NEAR(j1.effective_min, det / m22, 1e-9);
  EXPECT_NEAR(j2.diagonal_max, m22, 1e-12);
  EXPECT_NEAR(j2.effective_max, det / m11, 1e-9);
}

TEST(LoopStability, RangesSpanTheSampledPosesAndPayloads) {
  plant::ArmParams arm;
  const contract::Reference ref = contract::Reference::paper_eq23();
  const LoopStability light(arm, ref, 4.8, {0.0}, 0.1);
  const LoopStability both(arm, ref, 4.8, {0.0, 8.0}, 0.1);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LT(light.inertia()[j].effective_min, light.inertia()[j].effective_max);
    EXPECT_EQ(both.inertia()[j].diagonal_min, light.inertia()[j].diagonal_min);
    EXPECT_GT(both.inertia()[j].diagonal_max, light.inertia()[j].diagonal_max);
  }
}

TEST(LoopStability, BadArgumentsAreRefused) {
  plant::ArmParams arm;
  const contract::Reference ref = contract::Reference::paper_eq23();
  EXPECT_THROW(LoopStability(arm, ref, 1.0, {}, 0.1), ConfigError);
  EXPECT_THROW(LoopStability(arm, ref, 1.0, {0.0}, 0.0), ConfigError);
  EXPECT_THROW(LoopStability(arm, still({0.1}), 1.0, {0.0}, 0.1), ConfigError);
  const LoopStability loops(arm, ref, 1.0, {0.0}, 0.5);
  EXPECT_THROW(loops.check({PidGains::Zero()}), ConfigError);
}

}  // namespace
}  // namespace armloop::supervisor
