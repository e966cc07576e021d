// The load-time check of a run's PID gains (issue 19): every joint's gains, together, on the
// scenario's arm along its reference over its payloads (supervisor/loop_stability.h), and, when
// they are unstable, the largest common scale of every joint's design ω that is stable.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "supervisor/loop_stability.h"
#include "supervisor/run_config.h"

namespace armloop::supervisor {

struct GainCheckReport {
  bool checked = false;
  std::string not_checked_because;  // when !checked
  std::vector<double> payloads_kg;  // the payloads checked: the initial one and each event's
  double sample_period_s = 0;       // the reference linearized this often [s]
  std::vector<JointInertiaRange> inertia;
  LoopStabilityResult worst;  // of the gains as given
  // When unstable and every joint's gains are a pole placement on ω (no K1..K3 set by hand): the
  // largest c in (0, 1] for which the gains designed with c·ω on every joint are stable (to 1 %),
  // or none when no c found is.
  std::optional<double> stable_omega_scale;
  bool stable() const { return !checked || worst.stable(); }
};

// Checks cfg's gains (computed_torque joints: not checked, the whole run then). Pure.
GainCheckReport check_gains(const RunConfig& cfg, double sample_period_s);

// Where the inertia of a scan's pole placement comes from, per joint.
enum class DesignInertia {
  kAsGiven,
  kDiagonalMin,
  kDiagonalMax,
  kEffectiveMin,
  kEffectiveMax,
  kEffectiveMaxGravity,  // max 1/(M⁻¹)_jj, K1 also overcoming gravity's worst negative stiffness
  kRobust  // PD critically damped at ω on min 1/(M⁻¹)_jj, K1 over gravity, Ki by Routh on max M_jj
};

// The worst spectral radius of the triple-pole gains at scale·ω (each joint's own ω) on each
// joint's inertia from `inertia`, for each scale: what `armloop gains` prints. Pure.
struct GainScan {
  DesignInertia inertia;
  std::vector<double> scales;
  std::vector<LoopStabilityResult> results;
};
GainScan scan_gains(const RunConfig& cfg, const GainCheckReport& report, double sample_period_s,
                    DesignInertia inertia, const std::vector<double>& scales);

// The table `armloop gains` prints: the payloads, each joint's design, M_jj and 1/(M⁻¹)_jj ranges,
// the gains' verdict, and the scans.
std::string format_gain_report(const RunConfig& cfg, const GainCheckReport& report,
                               const std::vector<GainScan>& scans);

// What a refusal says: the spectral radius, where, the leading joint, and what ω would be stable.
std::string describe_unstable_gains(const GainCheckReport& report, const RunConfig& cfg);

}  // namespace armloop::supervisor
