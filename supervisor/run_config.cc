#include "supervisor/run_config.h"

#include "supervisor/metrics_params.h"

namespace armloop::supervisor {

namespace pb = ::armloop::scenario;

std::string RunConfig::controller_label() const {
  std::string label;
  for (const auto& c : controllers) {
    const std::string l = c.label();
    if (label.find(l) == std::string::npos) label += (label.empty() ? "" : ",") + l;
  }
  return label;
}

RunConfig resolve_run_config(const contract::ScenarioSource& source) {
  RunConfig cfg;
  static_cast<contract::RunBasics&>(cfg) = contract::resolve_basics(source);
  cfg.plant = plant::resolve_plant_config(source, cfg);
  cfg.controllers = controller::resolve_controllers(source, cfg);

  // The supervisor's own: what the metrics measure.
  const pb::Scenario& s = source.proto();
  const contract::ParamReader rd(source.check(), s, "", {s.duration_s(), cfg.joint_count()});
  cfg.transient_s = rd.read<double>(params::kScenario["transient_s"]);
  cfg.settle_band_rad = rd.read<double>(params::kScenario["settle_band_rad"]);
  return cfg;
}

RunConfig load_scenario(const std::string& path, std::optional<std::uint64_t> seed) {
  return parse_scenario(contract::read_scenario_text(path), path, seed);
}

RunConfig parse_scenario(const std::string& text, const std::string& path,
                         std::optional<std::uint64_t> seed,
                         const std::function<void(scenario::Scenario&)>& edit) {
  return resolve_run_config(contract::ScenarioSource::parse(text, path, seed, edit));
}

}  // namespace armloop::supervisor
