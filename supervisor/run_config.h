// A whole run's configuration, as the supervisor and the in-process runner see it: the basics
// every process agrees on (run_contract/run_basics.h), the plant's part
// (plant_service/plant_config.h), every joint's controller (controller_service/controller_config.h)
// and the supervisor's own metrics parameters. Each part is resolved by the same code its service
// runs, so a distributed run and an in-process one resolve one scenario identically.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "controller_service/controller_config.h"
#include "idl/scenario.pb.h"
#include "plant_service/plant_config.h"
#include "run_contract/run_basics.h"
#include "run_contract/scenario_file.h"
#include "supervisor/expectations.h"

namespace armloop::supervisor {

using contract::FaultSpec;
using controller::ControllerSpec;
using plant::EventSpec;

struct RunConfig : contract::RunBasics {
  plant::PlantConfig plant;
  std::vector<controller::ControllerSpec> controllers;  // one per joint
  double transient_s = 0.5;                             // metrics after the transient [s]
  double settle_band_rad = 0.01;      // settling: |e| stays within this band [rad]
  Expectations expect;                // what the run must reach (supervisor/verdict.h judges it)
  double gain_sample_period_s = 0.1;  // gain_check.sample_period_s: the check's reference poses [s]

  std::string controller_label() const;  // one label, or "a,b" when joints differ
};

// Whether resolving a scenario also checks its PID gains' stability (gain_check.h): what starts
// a run does; what only reads a run already made (recover, the monitor) does not, so that a run
// recorded before a scenario became refused can still be read.
enum class GainCheckOnLoad { kCheck, kSkip };

// Resolves every part and validates. Throws ConfigError "file:line: path: reason".
RunConfig resolve_run_config(const contract::ScenarioSource& source,
                             GainCheckOnLoad gains = GainCheckOnLoad::kCheck);

// Reads and resolves a scenario file. seed: when set, replaces the file's seed (initial weights,
// measurement noise): what `armloop run --seed` uses for seed studies without editing the file.
RunConfig load_scenario(const std::string& path, std::optional<std::uint64_t> seed = std::nullopt);
// The same from the file's text (as the supervisor ships it over DDS); `path` is where it was read
// from: it names the file in messages and anchors relative weight paths.
// `edit`, when given, changes the parsed scenario before it is resolved (a sweep's grid point).
RunConfig parse_scenario(const std::string& text, const std::string& path,
                         std::optional<std::uint64_t> seed = std::nullopt,
                         const std::function<void(scenario::Scenario&)>& edit = nullptr,
                         GainCheckOnLoad gains = GainCheckOnLoad::kCheck);

}  // namespace armloop::supervisor
