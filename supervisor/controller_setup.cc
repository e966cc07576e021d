#include "supervisor/controller_setup.h"

#include <filesystem>

#include "common/errors.h"
#include "controller_service/neuro_pid.h"
#include "supervisor/controller_factory.h"
#include "supervisor/weights_io.h"

namespace armloop::supervisor {

namespace fs = std::filesystem;

std::unique_ptr<controller::JointController> build_controller(const RunConfig& cfg, int joint) {
  auto c = make_controller(cfg, joint);
  const auto& spec = cfg.controllers.at(static_cast<std::size_t>(joint));
  if (!spec.load_weights.empty()) {
    auto* pid = dynamic_cast<controller::NeuroPid*>(c.get());
    if (pid == nullptr) {
      throw ConfigError("joint " + std::to_string(joint + 1) +
                        ": load_weights is only meaningful for neuro_pid");
    }
    pid->restore(load_weights(spec.load_weights, *pid));
  }
  return c;
}

ControllerSet build_controllers(const RunConfig& cfg) {
  ControllerSet set;
  for (int i = 0; i < cfg.joint_count(); ++i) set.push_back(build_controller(cfg, i));
  return set;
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
  const fs::path target = fs::path(spec.save_weights).is_absolute()
                              ? fs::path(spec.save_weights)
                              : fs::path(run_dir) / spec.save_weights;
  save_weights(target.string(), *pid, joint + 1, cfg.name);
  return target.string();
}

}  // namespace armloop::supervisor
