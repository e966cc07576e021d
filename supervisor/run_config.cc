#include "supervisor/run_config.h"

#include <cmath>

namespace armloop::supervisor {

namespace pb = ::armloop::scenario;
using contract::FieldCheck;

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
  const FieldCheck& r = source.check();
  if (s.has_transient_s()) {
    r.check(std::isfinite(s.transient_s()) && s.transient_s() >= 0.0 &&
                s.transient_s() < s.duration_s(),
            s, "transient_s", "transient_s",
            "must be in [0, duration_s), got " + FieldCheck::num(s.transient_s()));
    cfg.transient_s = s.transient_s();
  }
  if (s.has_settle_band_rad()) {
    r.check(contract::finite_positive(s.settle_band_rad()), s, "settle_band_rad", "settle_band_rad",
            "must be > 0 rad, got " + FieldCheck::num(s.settle_band_rad()));
    cfg.settle_band_rad = s.settle_band_rad();
  }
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
