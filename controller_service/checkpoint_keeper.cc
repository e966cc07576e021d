#include "controller_service/checkpoint_keeper.h"

#include "common/errors.h"
#include "controller_service/weights_io.h"

namespace armloop::controller {

CheckpointKeeper::CheckpointKeeper(const JointController& controller, int joint,
                                   std::uint64_t run_id, std::uint64_t period_steps)
    : period_steps_(period_steps) {
  if (controller.state_size() > kCheckpointStateBound) {
    throw ConfigError("joint " + std::to_string(joint) + ": " + controller.name() + "'s state is " +
                      std::to_string(controller.state_size()) + " values, a checkpoint carries " +
                      std::to_string(kCheckpointStateBound) +
                      " (neuro_ff with every joint's reference on a long arm: option inputs own)");
  }
  // Sized once: the periodic snapshots copy into it without allocating.
  snapshot_.state().resize(controller.state_size());
  snapshot_.controller(controller.name().substr(0, 32));
  snapshot_.joint(static_cast<std::uint16_t>(joint));
  snapshot_.run_id(run_id);
}

const msg::JointCheckpoint& CheckpointKeeper::snapshot(const JointController& controller,
                                                       std::uint64_t steps) {
  controller.save_state(snapshot_.state().data());
  snapshot_.step(static_cast<std::uint32_t>(steps));
  return snapshot_;
}

const msg::JointCheckpoint& CheckpointKeeper::final_snapshot(const JointController& controller,
                                                             std::uint64_t steps,
                                                             const std::string& scenario) {
  snapshot(controller, steps);
  snapshot_.checkpoint_text(format_controller_weights(controller, snapshot_.joint(), scenario));
  return snapshot_;
}

bool CheckpointKeeper::offer(const msg::JointCheckpoint& stored) {
  if (stored.run_id() != snapshot_.run_id() || stored.joint() != snapshot_.joint()) return false;
  offered_ = stored;
  has_offer_ = true;
  return true;
}

bool CheckpointKeeper::restore(JointController& controller) const {
  // Another kind of controller lays its state out otherwise, even at the same size: the name
  // must match before restore_state checks the size and the values.
  return has_offer_ && offered_.controller() == snapshot_.controller() &&
         controller.restore_state(offered_.state().data(), offered_.state().size());
}

}  // namespace armloop::controller
