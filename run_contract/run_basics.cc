#include "run_contract/run_basics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/errors.h"
#include "plant_service/arm_dynamics.h"
#include "run_contract/run_params.h"

namespace armloop::contract {
namespace {

namespace pb = ::armloop::scenario;

// The parameters this file reads (run_params.h).
const ParamSpec& kName = params::kScenario["name"];
const ParamSpec& kDescription = params::kScenario["description"];
const ParamSpec& kDurationS = params::kScenario["duration_s"];
const ParamSpec& kSeed = params::kScenario["seed"];
const ParamSpec& kTorqueLimit = params::kScenario["torque_limit"];
const ParamSpec& kTorqueLimits = params::kScenario["torque_limits_nm"];
const ParamSpec& kGravity = params::kArm["gravity"];
const ParamSpec& kDt = params::kArm["dt"];
const ParamSpec& kPayloadLink = params::kArm["payload_link"];
const ParamSpec& kLinkLength = params::kLink["length_m"];
const ParamSpec& kLinkMass = params::kLink["mass_kg"];
const ParamSpec& kLinkFriction = params::kLink["viscous_friction"];
const ParamSpec& kLinkDrive = params::kLink["drive_inertia"];
const ParamSpec& kOffset = params::kSinusoid["offset_rad"];
const ParamSpec& kAmplitude = params::kSinusoid["amplitude_rad"];
const ParamSpec& kPeriod = params::kSinusoid["period_s"];
const ParamSpec& kPhase = params::kSinusoid["phase_rad"];
const ParamSpec& kCheckpointPeriod = params::kFaults["checkpoint_period_s"];
const ParamSpec& kFaultTime = params::kFault["t_s"];
const ParamSpec& kFaultJoint = params::kFault["joint"];
const ParamSpec& kRestartAfter = params::kKillController["restart_after_s"];
const ParamSpec& kWindowDuration = params::kCommandWindow["duration_s"];
const ParamSpec& kDelay = params::kCommandWindow["delay_s"];
const ParamSpec& kCount = params::kCorruptCommands["count"];
static_assert(kMaxCommandDelaySteps == 256, "say the new limit in delay_s's rule (run_params.h)");
static_assert(kMaxRecordJointSteps == 4'000'000,
              "say the new limit in duration_s's rule (run_params.h)");
constexpr double kNoDuration = std::numeric_limits<double>::quiet_NaN();

// RunBasics::heaviest_inertia. The payloads as written (the plant's part validates them; a value
// that is not finite and >= 0 is left out here).
JointVector heaviest_inertia(const RunBasics& b, const pb::Scenario& s) {
  std::vector<double> payloads{0.0};
  const auto add = [&](double kg) {
    if (std::isfinite(kg) && kg >= 0.0) payloads.push_back(kg);
  };
  add(s.arm().initial_payload_kg());
  for (const pb::Event& e : s.events()) {
    if (e.has_payload()) add(e.payload().mass_kg());
  }
  const plant::ArmDynamics arm(b.arm);
  const int n = b.joint_count();
  JointVector heaviest = JointVector::Zero(n);
  JointVector q;
  const double duration = static_cast<double>(b.steps) * b.dt();
  for (double t = 0.0;; t = std::min(duration, t + 0.1)) {
    b.reference.position(t, q);
    for (const double kg : payloads) {
      const JointMatrix m = arm.mass_matrix(q, kg);
      for (int j = 0; j < n; ++j) heaviest[j] = std::max(heaviest[j], m(j, j));
    }
    if (t >= duration) break;
  }
  return heaviest;
}

plant::ArmParams resolve_arm(const pb::Scenario& s, const FieldCheck& r) {
  plant::ArmParams params;
  const pb::Arm& arm = s.arm();
  if (arm.links_size() > 0) {
    params.link_lengths.clear();
    params.link_masses.clear();
    params.viscous_friction.clear();
    bool friction = false, drives = false;
    for (int i = 0; i < arm.links_size(); ++i) {
      ParamReader link(r, arm.links(i), "arm.links[" + std::to_string(i) + "]");
      link.in_element(arm, "links", i);
      params.link_lengths.push_back(link.read<double>(kLinkLength));
      params.link_masses.push_back(link.read<double>(kLinkMass));
      params.viscous_friction.push_back(link.read<double>(kLinkFriction));
      friction = friction || params.viscous_friction.back() > 0.0;
      params.drive_inertia.push_back(link.read<double>(kLinkDrive));
      drives = drives || params.drive_inertia.back() > 0.0;
    }
    if (!friction) params.viscous_friction.clear();
    if (!drives) params.drive_inertia.clear();
    r.check(arm.links_size() <= kMaxJoints, arm, "links", "arm.links",
            "at most " + std::to_string(kMaxJoints) + " links, got " +
                std::to_string(arm.links_size()));
  }
  const ParamReader rd(r, arm, "arm", {kNoDuration, params.joint_count()});
  params.payload_link = static_cast<int>(rd.read<std::uint32_t>(kPayloadLink));
  params.gravity = rd.read<double>(kGravity);
  params.dt = rd.read<double>(kDt);
  params.validate();
  return params;
}

Reference resolve_reference(const pb::Scenario& s, int n, const FieldCheck& r) {
  const pb::Reference& ref = s.reference();
  if (!ref.has_sinusoids()) {
    r.check(n == 2, s, "reference", "reference",
            "required for a " + std::to_string(n) + "-link arm (paper_eq23 is for two links)");
    return Reference::paper_eq23();
  }
  const auto& sins = ref.sinusoids();
  r.check(sins.joint_size() == n, sins, "joint", "reference.sinusoids.joint",
          "expected one sinusoid per joint (" + std::to_string(n) + "), got " +
              std::to_string(sins.joint_size()));
  std::vector<Sinusoid> joints;
  for (int i = 0; i < n; ++i) {
    ParamReader joint(r, sins.joint(i), "reference.sinusoids.joint[" + std::to_string(i) + "]");
    joint.in_element(sins, "joint", i);
    const double period = joint.read<double>(kPeriod);
    const double offset = joint.read<double>(kOffset);
    const double amplitude = joint.read<double>(kAmplitude);
    joints.push_back({offset, amplitude, period, joint.read<double>(kPhase)});
  }
  return Reference(std::move(joints));
}

// Joints whose controller entry (its own, else joint 0's) is centralized. Entries that do not
// resolve are the controllers' to report (controller_config.h).
int centralized_joints(const pb::Scenario& s, int n) {
  int count = 0;
  for (int j = 1; j <= n; ++j) {
    const pb::JointController* entry = nullptr;
    for (const pb::JointController& c : s.controller()) {
      if (c.joint() == static_cast<unsigned>(j)) entry = &c;
    }
    if (entry == nullptr) {
      for (const pb::JointController& c : s.controller()) {
        if (c.joint() == 0) entry = &c;
      }
    }
    if (entry != nullptr && entry->kind_case() == pb::JointController::kComputedTorque) ++count;
  }
  return count;
}

FaultSpec resolve_fault(const RunBasics& b, const pb::Scenario& s, int i, const FieldCheck& r) {
  const pb::Faults& f = s.faults();
  const pb::Fault& x = f.script(i);
  const RunLimits limits{s.duration_s(), b.joint_count()};
  const std::string p = "faults.script[" + std::to_string(i) + "]";
  // Each of the fault's parameters, in its message; an unset one is named at the fault's line.
  const auto reader = [&](const google::protobuf::Message& m, const std::string& path) {
    ParamReader rd(r, m, path, limits);
    rd.in_element(f, "script", i);
    return rd;
  };
  FaultSpec fs;
  const ParamReader fault = reader(x, p);
  fs.t_s = fault.read<double>(kFaultTime);
  fs.step = b.steps_of(fs.t_s);
  fs.joint = static_cast<int>(fault.read<std::uint32_t>(kFaultJoint));
  switch (x.action_case()) {
    case pb::Fault::kKillController:
      fs.kind = FaultSpec::Kind::kKillController;
      fs.restart_after_s =
          reader(x.kill_controller(), p + ".kill_controller").read_optional<double>(kRestartAfter);
      break;
    case pb::Fault::kDropCommands:
    case pb::Fault::kDelayCommands: {
      const bool drop = x.action_case() == pb::Fault::kDropCommands;
      const ParamReader window = reader(drop ? x.drop_commands() : x.delay_commands(),
                                        p + (drop ? ".drop_commands" : ".delay_commands"));
      fs.kind = drop ? FaultSpec::Kind::kDropCommands : FaultSpec::Kind::kDelayCommands;
      fs.window_steps =
          std::max<std::uint64_t>(1, b.steps_of(window.read<double>(kWindowDuration)));
      // delay_s's rule is in steps (kCommandWindow's rule): checked here.
      const double delay = window.get<double>(kDelay).value_or(0.0);
      if (drop) {
        if (delay != 0.0) window.fail(kDelay, "only for delay_commands");
      } else {
        if (!(finite_positive(delay) && b.steps_of(delay) >= 1 &&
              b.steps_of(delay) <= kMaxCommandDelaySteps)) {
          window.fail(kDelay, "must be 1.." + std::to_string(kMaxCommandDelaySteps) +
                                  " steps, got " + FieldCheck::num(delay) + " s");
        }
        fs.delay_steps = b.steps_of(delay);
      }
      break;
    }
    case pb::Fault::kCorruptCommands:
      fs.kind = FaultSpec::Kind::kCorruptCommands;
      fs.count = reader(x.corrupt_commands(), p + ".corrupt_commands").read<std::uint32_t>(kCount);
      break;
    case pb::Fault::ACTION_NOT_SET:
      r.fail(f, "script", i, p,
             "no action (kill_controller, drop_commands, delay_commands or corrupt_commands)");
  }
  return fs;
}

}  // namespace

RunBasics resolve_basics(const ScenarioSource& source) {
  const pb::Scenario& s = source.proto();
  const FieldCheck& r = source.check();
  RunBasics b;
  const ParamReader top(r, s, "");
  b.name = top.read<std::string>(kName);
  b.description = top.read<std::string>(kDescription);
  b.arm = resolve_arm(s, r);
  const int n = b.joint_count();

  const double duration_s = top.read<double>(kDurationS);
  b.steps = b.steps_of(duration_s);
  if (b.steps < 1) top.fail(kDurationS, "shorter than one step");
  // dt and duration_s are bounded (run_params.h): steps ≤ 3.6·10^8, no overflow below.
  const std::uint64_t joint_steps = b.steps * static_cast<std::uint64_t>(n);
  if (joint_steps > kMaxRecordJointSteps) {
    top.fail(kDurationS, FieldCheck::num(duration_s) + " s at dt = " + FieldCheck::num(b.dt()) +
                             " s is " + std::to_string(b.steps) + " steps × " + std::to_string(n) +
                             " joints = " + std::to_string(joint_steps) +
                             " joint-steps, more than the " + std::to_string(kMaxRecordJointSteps) +
                             " a record holds (run_basics.h): shorten the run or raise arm.dt");
  }

  b.reference = resolve_reference(s, n, r);
  b.seed = top.read<std::uint64_t>(kSeed);
  b.torque_limit = top.read_optional<double>(kTorqueLimit);
  const int limits = top.size(kTorqueLimits);
  if (limits != 0 && limits != n) {
    top.fail(kTorqueLimits,
             "one per joint (" + std::to_string(n) + "), got " + std::to_string(limits));
  }
  for (int j = 0; j < limits; ++j)
    b.joint_torque_limits.push_back(top.read<double>(kTorqueLimits, j));

  JointVector q_d0;
  b.reference.position(0.0, q_d0);
  const JointMatrix m_start = plant::ArmDynamics(b.arm).mass_matrix(q_d0, 0.0);
  b.nominal_inertia = JointVector::Zero(n);
  for (int j = 0; j < n; ++j) {
    b.nominal_inertia[j] =
        s.arm().links_size() == 0 ? plant::kPaperNominalInertia[j] : m_start(j, j);
  }
  b.heaviest_inertia = heaviest_inertia(b, s);
  b.plant_state_readers = 1 + centralized_joints(s, n);

  const pb::Faults& f = s.faults();
  const ParamReader faults(r, f, "faults");
  const double checkpoint_period_s = faults.read<double>(kCheckpointPeriod);
  b.checkpoint_period_steps = b.steps_of(checkpoint_period_s);
  if (b.checkpoint_period_steps < 1) {
    faults.fail(kCheckpointPeriod,
                "must be at least one step, got " + FieldCheck::num(checkpoint_period_s));
  }
  for (int i = 0; i < f.script_size(); ++i) b.fault_script.push_back(resolve_fault(b, s, i, r));
  std::stable_sort(b.fault_script.begin(), b.fault_script.end(),
                   [](const FaultSpec& a, const FaultSpec& c) { return a.step < c.step; });
  return b;
}

const char* FaultSpec::name() const {
  switch (kind) {
    case Kind::kKillController:
      return "kill_controller";
    case Kind::kDropCommands:
      return "drop_commands";
    case Kind::kDelayCommands:
      return "delay_commands";
    case Kind::kCorruptCommands:
      return "corrupt_commands";
  }
  return "?";
}

}  // namespace armloop::contract
