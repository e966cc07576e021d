#include "run_contract/run_basics.h"

#include <cmath>

#include "common/errors.h"
#include "plant_service/arm_dynamics.h"

namespace armloop::contract {
namespace {

namespace pb = ::armloop::scenario;

plant::ArmParams resolve_arm(const pb::Scenario& s, const FieldCheck& r) {
  plant::ArmParams params;
  const pb::Arm& arm = s.arm();
  if (arm.links_size() > 0) {
    params.link_lengths.clear();
    params.link_masses.clear();
    params.viscous_friction.clear();
    bool friction = false;
    for (int i = 0; i < arm.links_size(); ++i) {
      const pb::Link& l = arm.links(i);
      const std::string p = "arm.links[" + std::to_string(i) + "]";
      r.check(finite_positive(l.length_m()), arm, "links", p + ".length_m",
              "must be > 0 m, got " + FieldCheck::num(l.length_m()), i);
      r.check(finite_positive(l.mass_kg()), arm, "links", p + ".mass_kg",
              "must be > 0 kg, got " + FieldCheck::num(l.mass_kg()), i);
      r.check(std::isfinite(l.viscous_friction()) && l.viscous_friction() >= 0.0, arm, "links",
              p + ".viscous_friction", "must be >= 0, got " + FieldCheck::num(l.viscous_friction()),
              i);
      params.link_lengths.push_back(l.length_m());
      params.link_masses.push_back(l.mass_kg());
      params.viscous_friction.push_back(l.viscous_friction());
      friction = friction || l.viscous_friction() > 0.0;
    }
    if (!friction) params.viscous_friction.clear();
    r.check(arm.links_size() <= kMaxJoints, arm, "links", "arm.links",
            "at most " + std::to_string(kMaxJoints) + " links, got " +
                std::to_string(arm.links_size()));
  }
  if (arm.payload_link() != 0) {
    r.check(arm.payload_link() <= static_cast<unsigned>(params.joint_count()), arm, "payload_link",
            "arm.payload_link",
            "must be 0 (the last link) or 1.." + std::to_string(params.joint_count()) + ", got " +
                std::to_string(arm.payload_link()));
    params.payload_link = static_cast<int>(arm.payload_link());
  }
  if (arm.has_gravity()) {
    r.check(std::isfinite(arm.gravity()) && arm.gravity() >= 0.0, arm, "gravity", "arm.gravity",
            "must be >= 0 m/s², got " + FieldCheck::num(arm.gravity()));
    params.gravity = arm.gravity();
  }
  if (arm.has_dt()) {
    r.check(finite_positive(arm.dt()) && arm.dt() <= 0.1, arm, "dt", "arm.dt",
            "must be in (0, 0.1] s, got " + FieldCheck::num(arm.dt()));
    params.dt = arm.dt();
  }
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
    const pb::Sinusoid& j = sins.joint(i);
    const std::string p = "reference.sinusoids.joint[" + std::to_string(i) + "]";
    r.check(finite_positive(j.period_s()), sins, "joint", p + ".period_s",
            "must be > 0 s, got " + FieldCheck::num(j.period_s()), i);
    r.check(std::isfinite(j.offset_rad()) && std::isfinite(j.amplitude_rad()) &&
                std::isfinite(j.phase_rad()),
            sins, "joint", p, "offset, amplitude and phase must be finite", i);
    joints.push_back({j.offset_rad(), j.amplitude_rad(), j.period_s(), j.phase_rad()});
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
  const int n = b.joint_count();
  const std::string p = "faults.script[" + std::to_string(i) + "]";
  FaultSpec fs;
  r.check(std::isfinite(x.t_s()) && x.t_s() >= 0.0 && x.t_s() < s.duration_s(), f, "script",
          p + ".t_s", "must be in [0, duration_s), got " + FieldCheck::num(x.t_s()), i);
  fs.t_s = x.t_s();
  fs.step = b.steps_of(x.t_s());
  r.check(x.joint() >= 1 && x.joint() <= static_cast<unsigned>(n), f, "script", p + ".joint",
          "must be 1.." + std::to_string(n) + ", got " + std::to_string(x.joint()), i);
  fs.joint = static_cast<int>(x.joint());
  switch (x.action_case()) {
    case pb::Fault::kKillController:
      fs.kind = FaultSpec::Kind::kKillController;
      if (x.kill_controller().has_restart_after_s()) {
        const double ra = x.kill_controller().restart_after_s();
        r.check(std::isfinite(ra) && ra >= 0.0 && ra <= 600.0, f, "script",
                p + ".kill_controller.restart_after_s",
                "must be in [0, 600] s, got " + FieldCheck::num(ra), i);
        fs.restart_after_s = ra;
      }
      break;
    case pb::Fault::kDropCommands:
    case pb::Fault::kDelayCommands: {
      const bool drop = x.action_case() == pb::Fault::kDropCommands;
      const pb::CommandWindow& w = drop ? x.drop_commands() : x.delay_commands();
      const std::string wp = p + (drop ? ".drop_commands" : ".delay_commands");
      fs.kind = drop ? FaultSpec::Kind::kDropCommands : FaultSpec::Kind::kDelayCommands;
      r.check(finite_positive(w.duration_s()) && w.duration_s() <= s.duration_s(), f, "script",
              wp + ".duration_s",
              "must be in (0, duration_s], got " + FieldCheck::num(w.duration_s()), i);
      fs.window_steps = std::max<std::uint64_t>(1, b.steps_of(w.duration_s()));
      if (drop) {
        r.check(w.delay_s() == 0.0, f, "script", wp + ".delay_s", "only for delay_commands", i);
      } else {
        r.check(finite_positive(w.delay_s()) && b.steps_of(w.delay_s()) >= 1 &&
                    b.steps_of(w.delay_s()) <= kMaxCommandDelaySteps,
                f, "script", wp + ".delay_s",
                "must be 1.." + std::to_string(kMaxCommandDelaySteps) + " steps, got " +
                    FieldCheck::num(w.delay_s()) + " s",
                i);
        fs.delay_steps = b.steps_of(w.delay_s());
      }
      break;
    }
    case pb::Fault::kCorruptCommands:
      fs.kind = FaultSpec::Kind::kCorruptCommands;
      fs.count = x.corrupt_commands().count() == 0 ? 1000 : x.corrupt_commands().count();
      r.check(fs.count <= 1000000, f, "script", p + ".corrupt_commands.count",
              "at most 10^6, got " + std::to_string(fs.count), i);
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
  b.name = s.name();
  b.description = s.description();
  r.check(!s.name().empty(), s, "name", "name", "required (the run's name)");
  b.arm = resolve_arm(s, r);
  const int n = b.joint_count();

  r.check(finite_positive(s.duration_s()) && s.duration_s() <= 3600.0, s, "duration_s",
          "duration_s", "must be in (0, 3600] s, got " + FieldCheck::num(s.duration_s()));
  b.steps = b.steps_of(s.duration_s());
  r.check(b.steps >= 1, s, "duration_s", "duration_s", "shorter than one step");

  b.reference = resolve_reference(s, n, r);
  b.seed = s.seed();
  if (s.has_torque_limit()) {
    r.check(finite_positive(s.torque_limit()), s, "torque_limit", "torque_limit",
            "must be > 0 N·m, got " + FieldCheck::num(s.torque_limit()));
    b.torque_limit = s.torque_limit();
  }

  JointVector q_d0;
  b.reference.position(0.0, q_d0);
  const JointMatrix m_start = plant::ArmDynamics(b.arm).mass_matrix(q_d0, 0.0);
  b.nominal_inertia = JointVector::Zero(n);
  for (int j = 0; j < n; ++j) {
    b.nominal_inertia[j] =
        s.arm().links_size() == 0 ? plant::kPaperNominalInertia[j] : m_start(j, j);
  }
  b.plant_state_readers = 1 + centralized_joints(s, n);

  const pb::Faults& f = s.faults();
  if (f.has_checkpoint_period_s()) {
    r.check(finite_positive(f.checkpoint_period_s()) && b.steps_of(f.checkpoint_period_s()) >= 1, f,
            "checkpoint_period_s", "faults.checkpoint_period_s",
            "must be at least one step, got " + FieldCheck::num(f.checkpoint_period_s()));
    b.checkpoint_period_steps = b.steps_of(f.checkpoint_period_s());
  } else {
    b.checkpoint_period_steps = std::max<std::uint64_t>(1, b.steps_of(0.5));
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
