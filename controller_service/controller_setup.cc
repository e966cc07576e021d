#include "controller_service/controller_setup.h"

#include <filesystem>

#include "common/errors.h"
#include "controller_service/controller_factory.h"
#include "controller_service/neuro_ff.h"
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
    auto* ff = dynamic_cast<NeuroFf*>(c.get());
    if (pid == nullptr && ff == nullptr) {
      throw ConfigError(spec.load_weights_at + ": joint " + std::to_string(joint + 1) +
                        ": load_weights is only meaningful for neuro_pid and neuro_ff");
    }
    try {
      const std::string text = weights_text ? *weights_text : read_weights_text(spec.load_weights);
      if (pid != nullptr) pid->restore(parse_weights(text, spec.load_weights, *pid));
      if (ff != nullptr) parse_ff_weights(text, spec.load_weights, *ff);
    } catch (const InputError& e) {
      // The scenario's line that names the file, then the file's own place and reason.
      throw ConfigError(spec.load_weights_at + ": " + e.what());
    }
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

std::vector<std::string> read_checkpoints(const contract::RunBasics& basics,
                                          const std::vector<ControllerSpec>& specs) {
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ControllerSpec& spec = specs[i];
    if (spec.load_weights.empty()) {
      texts.emplace_back();
      continue;
    }
    try {
      texts.push_back(read_weights_text(spec.load_weights));
    } catch (const InputError& e) {
      throw ConfigError(spec.load_weights_at + ": " + e.what());
    }
    // Parsed and fitted to its controller here, not first in the controller's process: a bad
    // checkpoint is refused before anything starts.
    build_controller(basics, spec, static_cast<int>(i), &texts.back());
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
  const std::string text = format_controller_weights(c, joint + 1, scenario_name);
  if (text.empty()) {
    throw InputError("joint " + std::to_string(joint + 1) +
                     ": save_weights is only meaningful for neuro_pid and neuro_ff");
  }
  const std::string target = weights_target(spec, run_dir);
  write_weights_text(target, text);
  return target;
}

}  // namespace armloop::controller
