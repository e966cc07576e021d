// Every scenario parameter table (each service declares its own part: run_contract/run_params.h,
// plant_service/plant_params.h, controller_service/controller_params.h,
// supervisor/metrics_params.h) and the scenario's structural fields, which are no parameter: what
// docs/scenario-parameters.md is generated from (tests/run_contract/scenario_params_main.cc,
// `armloop-scenario-params`), and what tests/run_contract/param_table_test.cc checks against
// idl/scenario.proto.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "common/joint_vector.h"
#include "controller_service/controller_params.h"
#include "idl/scenario.pb.h"
#include "plant_service/plant_params.h"
#include "run_contract/param_table.h"
#include "run_contract/run_params.h"
#include "supervisor/metrics_params.h"

namespace armloop::supervisor {

inline std::vector<contract::ParamTable> scenario_param_tables() {
  namespace run = contract::params;
  namespace plant_p = plant::params;
  namespace ctrl = controller::params;
  return {run::kScenario,
          params::kScenario,
          run::kArm,
          plant_p::kArm,
          run::kLink,
          run::kSinusoid,
          plant_p::kInitialState,
          plant_p::kEvent,
          plant_p::kPayloadChange,
          ctrl::kJointController,
          ctrl::kPidGains,
          ctrl::kNeuroPid,
          ctrl::kNeuroPidOption,
          ctrl::kNeuroPidScale,
          ctrl::kNeuroFf,
          ctrl::kNeuroFfOption,
          ctrl::kComputedTorque,
          plant_p::kMeasurement,
          run::kFaults,
          plant_p::kFaults,
          run::kFault,
          run::kKillController,
          run::kCommandWindow,
          run::kCorruptCommands,
          plant_p::kDivergence,
          params::kExpectations,
          params::kJointExpectation,
          params::kGainCheck};
}

// The fields that hold the scenario's structure: nested messages, lists of messages, the choices
// of a oneof. Hand-written: a table would add nothing to them.
static_assert(kMaxJoints == 16, "say the new limit in Arm.links' note");
inline std::vector<contract::StructuralField> scenario_structural_fields() {
  constexpr const char* kScenario = "armloop.scenario.Scenario";
  return {
      {kScenario, "arm", "the arm; absent: the paper's two-link arm"},
      {kScenario, "reference",
       "q_d(t), what every joint follows; absent: the paper's eq. 23 "
       "(two-link arms only)"},
      {kScenario, "initial", "the initial state; absent: on the reference, at its velocity"},
      {kScenario, "events", "payload changes at given times, applied in time order (plant)"},
      {kScenario, "controller",
       "which controller runs each joint: a joint's own entry, else the entry with joint 0; "
       "every joint needs one (each controller process resolves its own)"},
      {kScenario, "measurement", "the encoders' noise and quantization; absent: exact"},
      {kScenario, "faults",
       "what the plant does with a lost controller, and scripted faults "
       "(docs/faults.md)"},
      {kScenario, "divergence",
       "where the run counts as diverged: stopped at once, exit 3 (docs/faults.md, "
       "\"Verdicts\")"},
      {kScenario, "expect",
       "what the run must reach, checked like a test, and what may happen without making it "
       "degraded (docs/faults.md, \"Verdicts\")"},
      {kScenario, "gain_check",
       "the load-time check that every joint's PID gains are stable at dt on the arm along the "
       "reference (docs/method.md); absent: refuse unstable gains"},
      {"armloop.scenario.Expectations", "joint",
       "per joint (its own entry, else the entry with joint 0); none: no bound"},
      {"armloop.scenario.Arm", "links",
       "one per link, base to tip, at most 16; none: the paper's two-link arm (l = 0.5, 0.5 m; "
       "m = 10, 8 kg; no friction)"},
      {"armloop.scenario.Reference", "paper_eq23",
       "the paper's eq. 23: q_d1 = −0.77 + 0.8 sin(2πt/4.8 − π/2), q_d2 = −0.8 − 0.8 sin(2πt/4.8 − "
       "π/2); two links only"},
      {"armloop.scenario.Reference", "sinusoids", "one sinusoid per joint"},
      {"armloop.scenario.Sinusoids", "joint",
       "one per joint, base to tip: exactly as many as the arm has joints"},
      {"armloop.scenario.Event", "payload",
       "the only action: the payload at the tip (of payload_link) from then on; an event needs "
       "one"},
      {"armloop.scenario.JointController", "fixed_pid", "fixed-gain PID, eq. 3"},
      {"armloop.scenario.JointController", "neuro_pid",
       "the paper's neuro-adaptive PID (sections III-V); S1 = 10 hidden units, fixed at compile "
       "time"},
      {"armloop.scenario.JointController", "neuro_ff",
       "armloop's predictive feed-forward variant: the PID plus the joint's learned acceleration "
       "model inverted on the reference (docs/method.md)"},
      {"armloop.scenario.JointController", "computed_torque",
       "computed torque on the nominal model: reads the whole arm's state (centralized)"},
      {"armloop.scenario.FixedPid", "gains", "its gains"},
      {"armloop.scenario.NeuroPid", "initial_gains", "K0, the gains the adaptation starts from"},
      {"armloop.scenario.NeuroFf", "gains", "the feedback PID's gains (fixed)"},
      {"armloop.scenario.Faults", "script",
       "scripted faults, in time order; in-process runs ignore them (no processes to kill)"},
      {"armloop.scenario.Fault", "kill_controller",
       "the launcher kills the joint's controller process (SIGKILL)"},
      {"armloop.scenario.Fault", "drop_commands", "the controller sends no command in the window"},
      {"armloop.scenario.Fault", "delay_commands", "the controller sends each command late"},
      {"armloop.scenario.Fault", "corrupt_commands",
       "the launcher starts armloop-fault-injector, which sends bad commands"},
  };
}

inline const char* scenario_params_preamble() {
  return "# Scenario parameters\n"
         "\n"
         "<!-- Generated from the parameter tables of the code: do not edit. Regenerate with\n"
         "     build/release/tests/armloop-scenario-params --write docs/scenario-parameters.md\n"
         "     (ctest -L lint fails while this page differs from the tables). -->\n"
         "\n"
         "Every field of a scenario file (`idl/scenario.proto`, protobuf text format; see\n"
         "docs/interfaces.md), message by message: each parameter with its default, bounds, unit,\n"
         "meaning, the paper's symbol and equation where it has one, and the file that reads and\n"
         "checks it. Each is declared once, in its service's table (`run_contract/run_params.h`,\n"
         "`plant_service/plant_params.h`, `controller_service/controller_params.h`,\n"
         "`supervisor/metrics_params.h`; the format is `run_contract/param_table.h`), and read "
         "through\n"
         "it: a bad value is rejected with `file:line: path: must be in (0, 3600] s, got 5`. The\n"
         "structural fields (nested messages, lists, the choices of a oneof) say what they hold.\n"
         "\n"
         "- **default**: what an unset field reads as. *required*: the file must give it (a "
         "number\n"
         "  without presence reads 0 when unset, which its bounds reject). *none*: unset turns "
         "the\n"
         "  feature off. The neuro-PID's constants, options and scales default to the `variant`'s\n"
         "  preset (`paper`; `normalized` where it differs).\n"
         "- **bounds**: `(a, b]` is open at a, closed at b; integers `1..n`; `n` is the arm's "
         "joint\n"
         "  count, `duration_s` the scenario's; *finite*: any finite number. A rule after `;` is\n"
         "  checked by the resolver itself.\n"
         "- **type**: as in the proto; a `repeated double` parameter has one value per joint, "
         "base\n"
         "  to tip.\n";
}

inline void write_scenario_parameters(std::ostream& out) {
  contract::write_param_markdown(out, *scenario::Scenario::descriptor(), scenario_param_tables(),
                                 scenario_structural_fields(), scenario_params_preamble());
}

}  // namespace armloop::supervisor
