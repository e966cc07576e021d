#include "supervisor/gain_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "run_contract/field_check.h"

namespace armloop::supervisor {
namespace {

using contract::FieldCheck;

double inertia_of(const ControllerSpec& c, const JointInertiaRange& r, DesignInertia from) {
  switch (from) {
    case DesignInertia::kAsGiven:
      return c.design.inertia;
    case DesignInertia::kDiagonalMin:
      return r.diagonal_min;
    case DesignInertia::kDiagonalMax:
      return r.diagonal_max;
    case DesignInertia::kEffectiveMin:
      return r.effective_min;
    case DesignInertia::kRobust:
      return r.effective_min;
    case DesignInertia::kEffectiveMax:
    case DesignInertia::kEffectiveMaxGravity:
      return r.effective_max;
  }
  return c.design.inertia;
}

std::vector<controller::PidGains> scaled_gains(const RunConfig& cfg, double scale,
                                               const std::vector<JointInertiaRange>& inertia = {},
                                               DesignInertia from = DesignInertia::kAsGiven) {
  std::vector<controller::PidGains> g;
  for (std::size_t j = 0; j < cfg.controllers.size(); ++j) {
    const ControllerSpec& c = cfg.controllers[j];
    const double in =
        from == DesignInertia::kAsGiven ? c.design.inertia : inertia_of(c, inertia[j], from);
    if (from == DesignInertia::kRobust) {
      const double w = scale * c.design.omega, dt = cfg.dt();
      const double kd = 2.0 * in * w;
      const double kp = in * w * w + std::max(0.0, -inertia[j].gravity_stiffness_min);
      const double ki = 0.2 * kd * kp / inertia[j].diagonal_max;
      g.push_back(controller::PidGains(-kp, -ki * dt, -kd / dt));
      continue;
    }
    g.push_back(controller::triple_pole_gains(in, scale * c.design.omega, cfg.dt()));
    if (from == DesignInertia::kEffectiveMaxGravity) {
      g.back()[0] -= std::max(0.0, -inertia[j].gravity_stiffness_min);  // K1 < 0: ε = q - q_d
    }
  }
  return g;
}

LoopStability loops_of(const RunConfig& cfg, const std::vector<double>& payloads,
                       double sample_period_s) {
  return LoopStability(cfg.arm, cfg.reference, static_cast<double>(cfg.steps) * cfg.dt(), payloads,
                       sample_period_s);
}

}  // namespace

GainCheckReport check_gains(const RunConfig& cfg, double sample_period_s) {
  GainCheckReport r;
  for (const ControllerSpec& c : cfg.controllers) {
    if (c.kind == ControllerSpec::Kind::kComputedTorque) {
      r.not_checked_because = "computed_torque is no per-joint PID";
      return r;
    }
  }
  r.sample_period_s = sample_period_s;
  r.payloads_kg.push_back(cfg.plant.initial_payload_kg);
  for (const EventSpec& e : cfg.plant.events) r.payloads_kg.push_back(e.value);
  const LoopStability loops = loops_of(cfg, r.payloads_kg, sample_period_s);
  r.checked = true;
  r.inertia = loops.inertia();
  std::vector<controller::PidGains> gains;
  for (const ControllerSpec& c : cfg.controllers) gains.push_back(c.gains);
  r.worst = loops.check(gains);
  const bool designed = std::none_of(cfg.controllers.begin(), cfg.controllers.end(),
                                     [](const ControllerSpec& c) { return c.design.overridden; });
  if (r.worst.stable() || !designed) return r;
  // Down from 1 by 5 % until stable, then halve the interval to 1 % of ω.
  double unstable = 1.0;
  double stable = 0.0;
  for (double c = 0.95; c > 0.01; c *= 0.95) {
    if (loops.check(scaled_gains(cfg, c)).stable()) {
      stable = c;
      break;
    }
    unstable = c;
  }
  if (stable == 0.0) return r;
  while (unstable - stable > 0.01 * stable) {
    const double mid = 0.5 * (stable + unstable);
    (loops.check(scaled_gains(cfg, mid)).stable() ? stable : unstable) = mid;
  }
  r.stable_omega_scale = stable;
  return r;
}

std::string describe_unstable_gains(const GainCheckReport& report, const RunConfig& cfg) {
  const int j = report.worst.leading_joint;
  const ControllerSpec& lead = cfg.controllers[static_cast<std::size_t>(j)];
  std::string s = "the PID gains are unstable at dt = " + FieldCheck::num(cfg.dt()) +
                  " s on this arm: the linearized loops' spectral radius is " +
                  FieldCheck::num(report.worst.spectral_radius) +
                  " (stable: < 1) at t = " + FieldCheck::num(report.worst.t_s) +
                  " s with payload " + FieldCheck::num(report.worst.payload_kg) +
                  " kg, a mode led by joint " + std::to_string(j + 1);
  const JointInertiaRange& in = report.inertia[static_cast<std::size_t>(j)];
  if (!lead.design.overridden) {
    s += " (gains designed on J = " + FieldCheck::num(lead.design.inertia) +
         " kg·m²; the inertia it feels while the others move, 1/(M⁻¹)_jj, is " +
         FieldCheck::num(in.effective_min) + "–" + FieldCheck::num(in.effective_max) + " kg·m²)";
  }
  if (report.stable_omega_scale) {
    const double c = *report.stable_omega_scale;
    s += "; the largest stable ω is " +
         FieldCheck::num(std::floor(c * lead.design.omega * 100) / 100) + " rad/s for joint " +
         std::to_string(j + 1) + " (" + FieldCheck::num(std::floor(c * 1000) / 10) +
         " % of every joint's ω)";
  } else if (std::any_of(cfg.controllers.begin(), cfg.controllers.end(),
                         [](const ControllerSpec& c) { return c.design.overridden; })) {
    s += "; K1..K3 are set by hand, so no stable ω is searched";
  } else {
    s += "; no scale of every joint's ω down to 1 % is stable";
  }
  return s + " (gain_check.on_unstable: off runs it anyway)";
}

GainScan scan_gains(const RunConfig& cfg, const GainCheckReport& report, double sample_period_s,
                    DesignInertia inertia, const std::vector<double>& scales) {
  GainScan scan{inertia, scales, {}};
  if (!report.checked) return scan;
  const LoopStability loops = loops_of(cfg, report.payloads_kg, sample_period_s);
  for (const double c : scales) {
    scan.results.push_back(loops.check(scaled_gains(cfg, c, report.inertia, inertia)));
  }
  return scan;
}

std::string format_gain_report(const RunConfig& cfg, const GainCheckReport& report,
                               const std::vector<GainScan>& scans) {
  if (!report.checked) return "not checked: " + report.not_checked_because + "\n";
  const auto fmt = [](const char* f, auto... v) {
    char b[256];
    std::snprintf(b, sizeof b, f, v...);
    return std::string(b);
  };
  std::string s = fmt("%d joints, dt = %g s, payloads", cfg.joint_count(), cfg.dt());
  for (const double p : report.payloads_kg) s += fmt(" %g", p);
  s += fmt(" kg, the reference every %g s", report.sample_period_s);
  s += "\n\njoint  controller         omega  J design   M_jj min..max       1/(M^-1)_jj "
       "min..max  "
       "M_jj/eff  min dG/dq\n";
  for (int j = 0; j < cfg.joint_count(); ++j) {
    const ControllerSpec& c = cfg.controllers[static_cast<std::size_t>(j)];
    const JointInertiaRange& r = report.inertia[static_cast<std::size_t>(j)];
    s += fmt("%5d  %-17s %6g  %-9s  %8.4g..%-8.4g   %8.4g..%-8.4g     %5.1f  %9.4g\n", j + 1,
             c.label().c_str(), c.design.omega,
             c.design.overridden ? "(K set)" : fmt("%.4g", c.design.inertia).c_str(),
             r.diagonal_min, r.diagonal_max, r.effective_min, r.effective_max,
             r.diagonal_max / r.effective_min, r.gravity_stiffness_min);
  }
  s +=
      fmt("\nthe gains as given: spectral radius %.6f at t = %g s, payload %g kg, joint %d "
          "leads: %s\n",
          report.worst.spectral_radius, report.worst.t_s, report.worst.payload_kg,
          report.worst.leading_joint + 1, report.worst.stable() ? "stable" : "UNSTABLE");
  if (!report.worst.stable()) {
    s += report.stable_omega_scale
             ? fmt("  stable with every joint's omega scaled by %.3g or less\n",
                   *report.stable_omega_scale)
             : std::string("  no scale of every joint's omega down to 1 % is stable\n");
  }
  const char* names[] = {"J as given",
                         "min M_jj",
                         "max M_jj",
                         "min 1/(M^-1)_jj",
                         "max 1/(M^-1)_jj",
                         "max 1/(M^-1)_jj, K1 over gravity's stiffness",
                         "robust PD on min 1/(M^-1)_jj, Ki by Routh on max M_jj"};
  for (const GainScan& g : scans) {
    s += fmt("\ntriple pole at scale x omega on %s:\n  scale   radius     t [s]  payload  lead\n",
             names[static_cast<int>(g.inertia)]);
    for (std::size_t i = 0; i < g.scales.size(); ++i) {
      const LoopStabilityResult& r = g.results[i];
      s += fmt("  %5.2f  %9.6f  %6.2f  %7g  %4d  %s\n", g.scales[i], r.spectral_radius, r.t_s,
               r.payload_kg, r.leading_joint + 1, r.stable() ? "stable" : "UNSTABLE");
    }
  }
  return s;
}

}  // namespace armloop::supervisor
