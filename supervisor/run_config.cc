#include "supervisor/run_config.h"

#include "supervisor/gain_check.h"
#include "supervisor/metrics_params.h"

namespace armloop::supervisor {

namespace pb = ::armloop::scenario;
using contract::ParamReader;
using contract::ParamSpec;

namespace {

const ParamSpec& kTransient = params::kScenario["transient_s"];
const ParamSpec& kSettleBand = params::kScenario["settle_band_rad"];
const ParamSpec& kSettleWithin = params::kExpectations["settle_within_s"];
const ParamSpec& kAllowScriptedLoss = params::kExpectations["allow_scripted_loss"];
const ParamSpec& kAllowedSamplesLost = params::kExpectations["allowed_samples_lost"];
const ParamSpec& kMaxMissedShare = params::kExpectations["max_missed_deadline_share"];
const ParamSpec& kAllowRefused = params::kExpectations["allow_refused_commands"];
const ParamSpec& kExpectJoint = params::kJointExpectation["joint"];
const ParamSpec& kMaxErrorAfterTransient =
    params::kJointExpectation["max_error_after_transient_rad"];
const ParamSpec& kRmsError = params::kJointExpectation["rms_error_rad"];
const ParamSpec& kMaxAbsTorque = params::kJointExpectation["max_abs_torque_nm"];
const ParamSpec& kTorqueTv = params::kJointExpectation["torque_total_variation_nm"];
const ParamSpec& kOnUnstable = params::kGainCheck["on_unstable"];
const ParamSpec& kGainSamplePeriod = params::kGainCheck["sample_period_s"];

// gain_check { ... }: unstable gains refused at the leading joint's controller entry.
void check_run_gains(const contract::ScenarioSource& source, const RunConfig& cfg) {
  const pb::Scenario& s = source.proto();
  const ParamReader rd(source.check(), s.gain_check(), "gain_check",
                       {s.duration_s(), cfg.joint_count()});
  const std::string mode = rd.read<std::string>(kOnUnstable);
  if (mode == "off") return;
  if (mode != "refuse") rd.fail(kOnUnstable, "unknown value '" + mode + "' (refuse or off)");
  const GainCheckReport report = check_gains(cfg, cfg.gain_sample_period_s);
  if (report.stable()) return;
  const ControllerSpec& lead =
      cfg.controllers[static_cast<std::size_t>(report.worst.leading_joint)];
  source.check().fail(s, "controller", lead.entry, "controller[" + std::to_string(lead.entry) + "]",
                      describe_unstable_gains(report, cfg));
}

// expect { ... }: a joint's own entry, else the joint-0 entry, else no bounds.
Expectations resolve_expectations(const contract::ScenarioSource& source, const RunConfig& cfg) {
  const pb::Scenario& s = source.proto();
  const contract::FieldCheck& r = source.check();
  const pb::Expectations& x = s.expect();
  const int n = cfg.joint_count();
  const contract::RunLimits limits{s.duration_s(), n};
  const ParamReader rd(r, x, "expect", limits);
  Expectations e;
  const int settles = rd.size(kSettleWithin);
  const int events = static_cast<int>(cfg.plant.events.size());
  r.check(
      settles == 0 || settles == events, x, "settle_within_s", rd.path_of(kSettleWithin),
      "one per scenario event (" + std::to_string(events) + "), got " + std::to_string(settles));
  for (int i = 0; i < settles; ++i) e.settle_within_s.push_back(rd.read<double>(kSettleWithin, i));
  e.allow_scripted_loss = rd.read<bool>(kAllowScriptedLoss);
  e.allowed_samples_lost = rd.read<std::uint32_t>(kAllowedSamplesLost);
  e.max_missed_deadline_share = rd.read<double>(kMaxMissedShare);
  e.allow_refused_commands = rd.read<bool>(kAllowRefused);

  std::vector<int> entry_of(static_cast<std::size_t>(n + 1), -1);  // joint (0: all) -> entry
  for (int i = 0; i < x.joint_size(); ++i) {
    const std::string p = "expect.joint[" + std::to_string(i) + "]";
    ParamReader jr(r, x.joint(i), p, limits);
    jr.in_element(x, "joint", i);
    const auto j = static_cast<std::size_t>(jr.read<std::uint32_t>(kExpectJoint));
    if (entry_of[j] >= 0) {
      jr.fail(kExpectJoint, "a second entry for joint " + std::to_string(j));
    }
    entry_of[j] = i;
  }
  for (int j = 1; j <= n; ++j) {
    const int i = entry_of[static_cast<std::size_t>(j)] >= 0 ? entry_of[static_cast<std::size_t>(j)]
                                                             : entry_of[0];
    JointExpectation je;
    if (i >= 0) {
      ParamReader jr(r, x.joint(i), "expect.joint[" + std::to_string(i) + "]", limits);
      jr.in_element(x, "joint", i);
      je.max_error_after_transient_rad = jr.read_optional<double>(kMaxErrorAfterTransient);
      je.rms_error_rad = jr.read_optional<double>(kRmsError);
      je.max_abs_torque_nm = jr.read_optional<double>(kMaxAbsTorque);
      je.torque_total_variation_nm = jr.read_optional<double>(kTorqueTv);
    }
    e.joints.push_back(je);
  }
  return e;
}

}  // namespace

std::string RunConfig::controller_label() const {
  std::string label;
  for (const auto& c : controllers) {
    const std::string l = c.label();
    if (label.find(l) == std::string::npos) label += (label.empty() ? "" : ",") + l;
  }
  return label;
}

RunConfig resolve_run_config(const contract::ScenarioSource& source, GainCheckOnLoad gains) {
  RunConfig cfg;
  static_cast<contract::RunBasics&>(cfg) = contract::resolve_basics(source);
  cfg.plant = plant::resolve_plant_config(source, cfg);
  cfg.controllers = controller::resolve_controllers(source, cfg);

  // The supervisor's own: what the metrics measure.
  const pb::Scenario& s = source.proto();
  const ParamReader rd(source.check(), s, "", {s.duration_s(), cfg.joint_count()});
  cfg.transient_s = rd.read<double>(kTransient);
  cfg.settle_band_rad = rd.read<double>(kSettleBand);
  cfg.expect = resolve_expectations(source, cfg);
  cfg.gain_sample_period_s =
      ParamReader(source.check(), s.gain_check(), "gain_check", {s.duration_s(), cfg.joint_count()})
          .read<double>(kGainSamplePeriod);
  if (gains == GainCheckOnLoad::kCheck) check_run_gains(source, cfg);
  return cfg;
}

RunConfig load_scenario(const std::string& path, std::optional<std::uint64_t> seed) {
  return parse_scenario(contract::read_scenario_text(path), path, seed);
}

RunConfig parse_scenario(const std::string& text, const std::string& path,
                         std::optional<std::uint64_t> seed,
                         const std::function<void(scenario::Scenario&)>& edit,
                         GainCheckOnLoad gains) {
  return resolve_run_config(contract::ScenarioSource::parse(text, path, seed, edit), gains);
}

}  // namespace armloop::supervisor
