// The plant's scenario parameters: what plant_config.cc reads (the initial payload and state, the
// payload events, the measurement, what the plant does when a joint's controller is lost), one
// table per scenario message (run_contract/param_table.h). docs/scenario-parameters.md is
// generated from them.
#pragma once

#include "run_contract/param_table.h"

namespace armloop::plant::params {

using contract::computed;
using contract::dflt;
using contract::dflt_str;
using contract::ge;
using contract::gt;
using contract::kDuration;
using contract::kNoBound;
using contract::le;
using contract::lt;
using contract::none;
using contract::ParamSpec;
using contract::ParamTable;
using PT = contract::ParamType;

inline constexpr ParamSpec kArmSpecs[] = {
    {"initial_payload_kg", PT::kDouble, dflt(0), ge(0), kNoBound, "kg",
     "the payload at t = 0 (events change it)"},
};
inline constexpr ParamTable kArm =
    contract::param_table("armloop.scenario.Arm", "plant_service/plant_config.cc", kArmSpecs);

inline constexpr ParamSpec kInitialStateSpecs[] = {
    {"offset_rad", PT::kDouble, none("q(0) = q_d(0)"), kNoBound, kNoBound, "rad",
     "q(0) = q_d(0) + offset", "", "", "one per joint; not with q_rad"},
    {"qdot_offset_rad_s", PT::kDouble, none("q̇(0) = q̇_d(0)"), kNoBound, kNoBound, "rad/s",
     "q̇(0) = q̇_d(0) + offset", "", "", "one per joint; not with qdot_rad_s"},
    {"q_rad", PT::kDouble, none("q(0) = q_d(0)"), kNoBound, kNoBound, "rad", "q(0), absolute", "",
     "", "one per joint; not with offset_rad"},
    {"qdot_rad_s", PT::kDouble, none("q̇(0) = q̇_d(0)"), kNoBound, kNoBound, "rad/s",
     "q̇(0), absolute", "", "", "one per joint; not with qdot_offset_rad_s"},
};
inline constexpr ParamTable kInitialState = contract::param_table(
    "armloop.scenario.InitialState", "plant_service/plant_config.cc", kInitialStateSpecs);

inline constexpr ParamSpec kEventSpecs[] = {
    {"t_s", PT::kDouble, dflt(0), ge(0), lt(kDuration), "s",
     "takes effect at the step boundary k = round(t_s / dt)"},
};
inline constexpr ParamTable kEvent =
    contract::param_table("armloop.scenario.Event", "plant_service/plant_config.cc", kEventSpecs);

inline constexpr ParamSpec kPayloadChangeSpecs[] = {
    {"mass_kg", PT::kDouble, dflt(0, "0 (dropped)"), ge(0), kNoBound, "kg",
     "the payload from then on"},
};
inline constexpr ParamTable kPayloadChange = contract::param_table(
    "armloop.scenario.PayloadChange", "plant_service/plant_config.cc", kPayloadChangeSpecs);

inline constexpr ParamSpec kMeasurementSpecs[] = {
    {"q_noise_rad", PT::kDouble, dflt(0), ge(0), kNoBound, "rad",
     "σ of the Gaussian noise on the measured q"},
    {"qdot_noise_rad_s", PT::kDouble, dflt(0), ge(0), kNoBound, "rad/s",
     "σ of the Gaussian noise on the measured q̇"},
    {"q_quantum_rad", PT::kDouble, dflt(0, "0 (none)"), ge(0), kNoBound, "rad",
     "encoder resolution: the measured q is rounded to a multiple"},
};
inline constexpr ParamTable kMeasurement = contract::param_table(
    "armloop.scenario.Measurement", "plant_service/plant_config.cc", kMeasurementSpecs);

// The plant's part of `faults` (docs/faults.md); the run's is in run_contract/run_params.h.
inline constexpr ParamSpec kFaultsSpecs[] = {
    {"fallback", PT::kString, dflt_str("brake"), kNoBound, kNoBound, "",
     "the torque on a lost joint: brake τ = −K_d q̇; hold the last torque (at most hold_max_s, "
     "then brake); zero",
     "", "", "brake, hold or zero"},
    {"brake_damping", PT::kDouble, computed("2 J_j · 10 rad/s, J_j the joint's nominal inertia"),
     ge(0), kNoBound, "N·m·s/rad", "K_d of the brake, per joint", "K_d", "",
     "one per joint, or none"},
    {"hold_max_s", PT::kDouble, dflt(0.5), ge(0), le(3600), "s",
     "`hold`: the last torque at most this long, then brake"},
    {"detect_periods", PT::kUInt32, dflt(3), ge(1), le(1000), "periods",
     "free-run: a joint is lost when its newest command is this many periods old (6 ms at "
     "500 Hz)"},
    {"ramp_steps", PT::kUInt32, dflt(50), kNoBound, le(100000), "steps",
     "the hand-over from the fallback back to the controller (0: at once)"},
    {"on_loss", PT::kString, dflt_str("hold"), kNoBound, kNoBound, "",
     "a lost controller: hold, the run goes on with the fallback; end, the run ends, incomplete",
     "", "", "hold or end"},
    // At least 1 ms: the plant keeps its clock in milliseconds (lockstep_barrier.h).
    {"lockstep_timeout_s", PT::kDouble, none("the plant's --hard-timeout, 5 s"), ge(0.001), le(600),
     "s", "lockstep: a joint is lost when its command for the step is this late"},
};
inline constexpr ParamTable kFaults =
    contract::param_table("armloop.scenario.Faults", "plant_service/plant_config.cc", kFaultsSpecs);

// Where the arm counts as diverged (plant_service/divergence.h; docs/faults.md, "Verdicts").
inline constexpr ParamSpec kDivergenceSpecs[] = {
    {"max_abs_q_rad", PT::kDouble, dflt(100, "100 (16 turns)"), gt(0), kNoBound, "rad",
     "a true |q_i| beyond this stops the run: diverged"},
    {"max_abs_qdot_rad_s", PT::kDouble, dflt(200), gt(0), kNoBound, "rad/s",
     "a true |q̇_i| beyond this stops the run: diverged"},
};
inline constexpr ParamTable kDivergence = contract::param_table(
    "armloop.scenario.DivergenceBounds", "plant_service/plant_config.cc", kDivergenceSpecs);

}  // namespace armloop::plant::params
