#include "controller_service/controller_setup.h"

#include <filesystem>

#include "common/errors.h"
#include "controller_service/controller_factory.h"
#include "controller_service/neuro_pid.h"
#include "controller_service/weights_io.h"

namespace armloop::controller {

namespace fs = std::filesystem;

std::unique_ptr<JointController> build_controller(const contract::RunBasics& basics,
                                                  const ControllerSpec& spec, int joint,
                                                  const std::string* weights_text) {
  auto c = make_controller(spec, basics.arm, joint);
  if (!spec.load_weights.empty()) {
    auto* pid = dynamic_cast<NeuroPid*>(c.get());
    if (pid == nullptr) {
      throw ConfigError("joint " + std::to_string(joint + 1) +
                        ": load_weights is only meaningful for neuro_pid");
    }
    pid->restore(weights_text ? parse_weights(*weights_text, spec.load_weights, *pid)
                              : load_weights(spec.load_weights, *pid));
  }
  return c;
}

ControllerSet build_controllers(const contract::RunBasics& basics,
                                const std::vector<ControllerSpec>& specs) {
  ControllerSet set;
  for (int i = 0; i < static_cast<int>(specs.size()); ++i) {
    set.push_back(build_controller(basics, specs[static_cast<std::size_t>(i)], i));
  }
  return set;
}

std::vector<std::string> read_checkpoints(const std::vector<ControllerSpec>& specs,
                                          const std::string& scenario_path) {
  std::vector<std::string> texts;
  for (const auto& spec : specs) {
    try {
      texts.push_back(spec.load_weights.empty() ? "" : read_weights_text(spec.load_weights));
    } catch (const InputError& e) {
      throw ConfigError(scenario_path + ": load_weights: " + e.what());
    }
  }
  return texts;
}

std::string weights_target(const ControllerSpec& spec, const std::string& run_dir) {
  if (spec.save_weights.empty()) return "";
  const fs::path p(spec.save_weights);
  return (p.is_absolute() ? p : fs::path(run_dir) / p).string();
}

std::string save_controller_weights(const std::string& scenario_name, const ControllerSpec& spec,
                                    int joint, const JointController& c,
                                    const std::string& run_dir) {
  if (spec.save_weights.empty()) return "";
  const auto* pid = dynamic_cast<const NeuroPid*>(&c);
  if (pid == nullptr) {
    throw InputError("joint " + std::to_string(joint + 1) +
                     ": save_weights is only meaningful for neuro_pid");
  }
  const std::string target = weights_target(spec, run_dir);
  save_weights(target, *pid, joint + 1, scenario_name);
  return target;
}

}  // namespace armloop::controller
