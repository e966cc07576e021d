#include "controller_service/plant_watch.h"

namespace armloop::controller {

std::optional<std::string> PlantWatch::on_status(const msg::ParticipantStatus& status) {
  if (status.participant() != "plant") return std::nullopt;
  seen_ = true;
  if (status.run_id() != run_id_) return std::nullopt;
  if (status.state() == msg::PARTICIPANT_RUNNING) {
    running_ = true;
    instance_ = status.instance();
  }
  if (instance_ != 0 && status.instance() != instance_) return std::nullopt;  // not the run's plant
  if (status.state() == msg::PARTICIPANT_DONE) done_ = true;
  if (status.state() == msg::PARTICIPANT_STOPPED) stopped_ = true;
  if (status.state() != msg::PARTICIPANT_FAILED) return std::nullopt;
  failed_ = true;
  return "the plant failed: " + status.message().to_string();
}

std::optional<std::string> PlantWatch::on_gone(const std::string& participant,
                                               std::uint64_t instance) {
  if (participant != "plant" || instance != instance_ || done_ || failed_ || stopped_) {
    return std::nullopt;
  }
  failed_ = true;
  return std::string("the plant vanished (its status lost liveliness)");
}

}  // namespace armloop::controller
