// The run contract's scenario parameters: what run_basics.cc reads (the arm, the run's length,
// the reference, the seed, the torque limit, the checkpoint period and the fault script), one
// table per scenario message (param_table.h). docs/scenario-parameters.md is generated from them.
#pragma once

#include "run_contract/param_table.h"

namespace armloop::contract::params {

using PT = ParamType;

inline constexpr ParamSpec kScenarioSpecs[] = {
    {"name", PT::kString, required(), kNoBound, kNoBound, "", "the run's name"},
    {"description", PT::kString, dflt_str(""), kNoBound, kNoBound, "",
     "what the run is, in a line (the summary and the report show it)"},
    {"duration_s", PT::kDouble, required(), gt(0), le(3600), "s",
     "run length; steps = round(duration_s / dt)", "", "",
     "at least one step; steps × joints at most 4 000 000 (what the record holds)"},
    {"seed", PT::kUInt64, dflt(0), kNoBound, kNoBound, "",
     "seeds the initial weights and the measurement noise: same seed, same record "
     "(`armloop run --seed` replaces it)"},
    {"torque_limit", PT::kDouble, none("no clamp"), gt(0), kNoBound, "N·m",
     "|u| clamp on every joint: the plant applies the clamped torque"},
    {"torque_limits_nm", PT::kDouble, none("torque_limit's"), gt(0), kNoBound, "N·m",
     "per joint, base to tip: each joint's |u| clamp, in place of torque_limit; every controller "
     "limits its command to it and the plant applies at most it",
     "", "", "one per joint, or none"},
};
inline constexpr ParamTable kScenario =
    param_table("armloop.scenario.Scenario", "run_contract/run_basics.cc", kScenarioSpecs);

inline constexpr ParamSpec kArmSpecs[] = {
    {"gravity", PT::kDouble, dflt(9.81), ge(0), kNoBound, "m/s²",
     "gravity, along −y in the arm's plane", "g"},
    // At least 10 µs: 100 kHz is beyond any joint servo loop (1-20 kHz), and duration_s's 3600 s
    // at it stay 3.6·10^8 steps, exact in a double; below, a typo (1e-300, 1e-9) meant a step
    // count past any record and a crash. The record's own limit is duration_s's rule.
    {"dt", PT::kDouble, dflt(0.002), ge(1e-5), le(0.1), "s",
     "the step of the plant (RK4) and of the controllers", "dt", "§V"},
    {"payload_link", PT::kUInt32, dflt(0, "0: the last link (the tool)"), ge(1), le(kJoints), "",
     "the link whose distal end carries the payload"},
};
inline constexpr ParamTable kArm =
    param_table("armloop.scenario.Arm", "run_contract/run_basics.cc", kArmSpecs);

inline constexpr ParamSpec kLinkSpecs[] = {
    {"length_m", PT::kDouble, required(), gt(0), kNoBound, "m", "the link's length", "l_i", "§V"},
    {"mass_kg", PT::kDouble, required(), gt(0), kNoBound, "kg",
     "the point mass at the link's distal end", "m_i", "§V"},
    {"viscous_friction", PT::kDouble, dflt(0), ge(0), kNoBound, "N·m·s/rad",
     "viscous friction of the joint (the paper has none)", "b_i", "§II"},
    {"drive_inertia", PT::kDouble, dflt(0), ge(0), kNoBound, "kg·m²",
     "the joint's motor rotor seen through its gear (r²J_m), added to M's diagonal; 0: direct "
     "drive (the paper's arm)",
     "r²J_m"},
};
inline constexpr ParamTable kLink =
    param_table("armloop.scenario.Link", "run_contract/run_basics.cc", kLinkSpecs);

inline constexpr ParamSpec kSinusoidSpecs[] = {
    {"offset_rad", PT::kDouble, dflt(0), kNoBound, kNoBound, "rad",
     "q_d = offset + amplitude · sin(2π t / period_s + phase)"},
    {"amplitude_rad", PT::kDouble, dflt(0), kNoBound, kNoBound, "rad", "the sinusoid's amplitude"},
    {"period_s", PT::kDouble, required(), gt(0), kNoBound, "s", "the sinusoid's period"},
    {"phase_rad", PT::kDouble, dflt(0), kNoBound, kNoBound, "rad", "the sinusoid's phase"},
};
inline constexpr ParamTable kSinusoid =
    param_table("armloop.scenario.Sinusoid", "run_contract/run_basics.cc", kSinusoidSpecs);

// The run's part of `faults`; the plant's is in plant_service/plant_params.h.
inline constexpr ParamSpec kFaultsSpecs[] = {
    {"checkpoint_period_s", PT::kDouble, dflt(0.5), gt(0), kNoBound, "s",
     "the controllers checkpoint their whole state this often (and at the end)", "", "",
     "at least one step"},
};
inline constexpr ParamTable kFaults =
    param_table("armloop.scenario.Faults", "run_contract/run_basics.cc", kFaultsSpecs);

inline constexpr ParamSpec kFaultSpecs[] = {
    {"t_s", PT::kDouble, dflt(0), ge(0), lt(kDuration), "s", "when: at the step round(t_s / dt)"},
    {"joint", PT::kUInt32, required(), ge(1), le(kJoints), "",
     "the joint whose controller the fault hits"},
};
inline constexpr ParamTable kFault =
    param_table("armloop.scenario.Fault", "run_contract/run_basics.cc", kFaultSpecs);

inline constexpr ParamSpec kKillControllerSpecs[] = {
    {"restart_after_s", PT::kDouble, none("never restarted"), ge(0), le(600), "s",
     "start the controller again this long after the kill"},
};
inline constexpr ParamTable kKillController = param_table(
    "armloop.scenario.KillController", "run_contract/run_basics.cc", kKillControllerSpecs);

inline constexpr ParamSpec kCommandWindowSpecs[] = {
    {"duration_s", PT::kDouble, required(), gt(0), le(kDuration), "s", "the window's length"},
    {"delay_s", PT::kDouble, dflt(0), kNoBound, kNoBound, "s",
     "delay_commands: each command is sent this much later", "", "",
     "drop_commands: 0; delay_commands: 1..256 steps (round(delay_s / dt))"},
};
inline constexpr ParamTable kCommandWindow = param_table(
    "armloop.scenario.CommandWindow", "run_contract/run_basics.cc", kCommandWindowSpecs);

inline constexpr ParamSpec kCorruptCommandsSpecs[] = {
    {"count", PT::kUInt32, dflt(1000, "1000 (0 reads as the default)"), kNoBound, le(1000000), "",
     "bad commands sent by a separate participant (armloop-fault-injector)"},
};
inline constexpr ParamTable kCorruptCommands = param_table(
    "armloop.scenario.CorruptCommands", "run_contract/run_basics.cc", kCorruptCommandsSpecs);

}  // namespace armloop::contract::params
