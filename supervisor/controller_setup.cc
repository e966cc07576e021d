#include "supervisor/controller_setup.h"

#include <filesystem>

#include "common/errors.h"
#include "controller_service/neuro_pid.h"
#include "supervisor/controller_factory.h"
#include "supervisor/weights_io.h"

namespace armloop::supervisor {

namespace fs = std::filesystem;

std::unique_ptr<controller::JointController> build_controller(const RunConfig& cfg, int joint,
                                                              const std::string* weights_text) {
  auto c = make_controller(cfg, joint);
  const auto& spec = cfg.controllers.at(static_cast<std::size_t>(joint));
  if (!spec.load_weights.empty()) {
    auto* pid = dynamic_cast<controller::NeuroPid*>(c.get());
    if (pid == nullptr) {
      throw ConfigError("joint " + std::to_string(joint + 1) +
                        ": load_weights is only meaningful for neuro_pid");
    }
    pid->restore(weights_text ? parse_weights(*weights_text, spec.load_weights, *pid)
                              : load_weights(spec.load_weights, *pid));
  }
  return c;
}

ControllerSet build_controllers(const RunConfig& cfg) {
  ControllerSet set;
  for (int i = 0; i < cfg.joint_count(); ++i) set.push_back(build_controller(cfg, i));
  return set;
}

std::vector<std::string> read_checkpoints(const RunConfig& cfg, const std::string& scenario_path) {
  std::vector<std::string> texts;
  for (const auto& spec : cfg.controllers) {
    try {
      texts.push_back(spec.load_weights.empty() ? "" : read_weights_text(spec.load_weights));
    } catch (const InputError& e) {
      throw ConfigError(scenario_path + ": load_weights: " + e.what());
    }
  }
  return texts;
}

std::string weights_target(const RunConfig& cfg, int joint, const std::string& run_dir) {
  const auto& spec = cfg.controllers.at(static_cast<std::size_t>(joint));
  if (spec.save_weights.empty()) return "";
  const fs::path p(spec.save_weights);
  return (p.is_absolute() ? p : fs::path(run_dir) / p).string();
}

std::string save_controller_weights(const RunConfig& cfg, int joint,
                                    const controller::JointController& c,
                                    const std::string& run_dir) {
  const auto& spec = cfg.controllers.at(static_cast<std::size_t>(joint));
  if (spec.save_weights.empty()) return "";
  const auto* pid = dynamic_cast<const controller::NeuroPid*>(&c);
  if (pid == nullptr) {
    throw InputError("joint " + std::to_string(joint + 1) +
                     ": save_weights is only meaningful for neuro_pid");
  }
  const std::string target = weights_target(cfg, joint, run_dir);
  save_weights(target, *pid, joint + 1, cfg.name);
  return target;
}

}  // namespace armloop::supervisor
