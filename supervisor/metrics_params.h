// The supervisor's own scenario parameters: what its metrics measure (run_config.cc reads them),
// a table of the Scenario message (run_contract/param_table.h). docs/scenario-parameters.md is
// generated from it.
#pragma once

#include "run_contract/param_table.h"

namespace armloop::supervisor::params {

inline constexpr contract::ParamSpec kScenarioSpecs[] = {
    {"transient_s", contract::ParamType::kDouble, contract::dflt(0.5), contract::ge(0),
     contract::lt(contract::kDuration), "s", "the metrics \"after the transient\" start here"},
    {"settle_band_rad", contract::ParamType::kDouble, contract::dflt(0.01), contract::gt(0),
     contract::kNoBound, "rad", "settling time: until |e| stays within this band"},
};
inline constexpr contract::ParamTable kScenario =
    contract::param_table("armloop.scenario.Scenario", "supervisor/run_config.cc", kScenarioSpecs);

// What a run must reach, and what it may go through without being degraded (run_config.cc reads
// them, verdict.cc judges them; docs/faults.md, "Verdicts").
inline constexpr contract::ParamSpec kExpectationsSpecs[] = {
    {"settle_within_s", contract::ParamType::kDouble, contract::none("no bound"), contract::ge(0),
     contract::kNoBound, "s", "each scenario event's settle time at most this", "", "",
     "one per scenario event, in time order, or none"},
    {"allow_scripted_loss", contract::ParamType::kBool, contract::dflt(0, "false"),
     contract::kNoBound, contract::kNoBound, "",
     "a joint lost to a scripted fault (and held by the plant) leaves the run ok"},
    {"allowed_samples_lost", contract::ParamType::kUInt32, contract::dflt(0), contract::kNoBound,
     contract::kNoBound, "steps", "steps the record may miss before the run is degraded"},
    {"max_missed_deadline_share", contract::ParamType::kDouble, contract::dflt(0.05),
     contract::ge(0), contract::le(1), "",
     "free-run: missed deadlines over steps above this make the run degraded"},
    {"allow_refused_commands", contract::ParamType::kBool, contract::dflt(0, "false"),
     contract::kNoBound, contract::kNoBound, "",
     "commands the plant refused (a scripted corrupt_commands) leave the run ok"},
};
inline constexpr contract::ParamTable kExpectations = contract::param_table(
    "armloop.scenario.Expectations", "supervisor/run_config.cc", kExpectationsSpecs);

inline constexpr contract::ParamSpec kJointExpectationSpecs[] = {
    {"joint", contract::ParamType::kUInt32, contract::dflt(0, "0 (every joint)"), contract::ge(0),
     contract::le(contract::kJoints), "", "the joint, 1..n; 0: every joint without its own entry"},
    {"max_error_after_transient_rad", contract::ParamType::kDouble, contract::none("no bound"),
     contract::gt(0), contract::kNoBound, "rad", "max |q − q_d| for t >= transient_s at most this"},
    {"rms_error_rad", contract::ParamType::kDouble, contract::none("no bound"), contract::gt(0),
     contract::kNoBound, "rad", "RMS of q − q_d over the run at most this"},
    {"max_abs_torque_nm", contract::ParamType::kDouble, contract::none("no bound"), contract::gt(0),
     contract::kNoBound, "N·m", "max |u| at most this"},
    {"torque_total_variation_nm", contract::ParamType::kDouble, contract::none("no bound"),
     contract::gt(0), contract::kNoBound, "N·m", "Σ |u(k) − u(k−1)| at most this"},
};
inline constexpr contract::ParamTable kJointExpectation = contract::param_table(
    "armloop.scenario.JointExpectation", "supervisor/run_config.cc", kJointExpectationSpecs);

// The load-time stability check of every joint's PID gains (run_config.cc, loop_stability.h).
inline constexpr contract::ParamSpec kGainCheckSpecs[] = {
    {"on_unstable", contract::ParamType::kString, contract::dflt_str("refuse"), contract::kNoBound,
     contract::kNoBound, "",
     "refuse: a scenario whose PID gains are unstable at its dt on the arm along the reference "
     "is refused (exit 2), naming the joint and the largest stable ω; off: not checked (to study "
     "an unstable design)"},
    {"sample_period_s", contract::ParamType::kDouble, contract::dflt(0.1), contract::ge(0.001),
     contract::kNoBound, "s", "the reference is linearized this often over the run"},
};
inline constexpr contract::ParamTable kGainCheck = contract::param_table(
    "armloop.scenario.GainCheck", "supervisor/run_config.cc", kGainCheckSpecs);

}  // namespace armloop::supervisor::params
