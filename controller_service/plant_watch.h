// What a controller knows of its run's plant, from the participants' status (armloop/status,
// common/dds_status.h): whether a plant is up at all, whether the run is under way (a controller
// starting then is a restart and resumes from its checkpoint, docs/faults.md "Restart and
// resume"), which plant process runs it, and whether that plant is done, failed or gone. Pure and
// deterministic: the node takes the samples (StatusWatch) and acts on what this says.
//
// The run's plant is the one that said RUNNING for this run, by its instance (random per process
// start): another plant may start and refuse to join (faults_plant_restart); its DONE, FAILED or
// going away are not the run's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "idl/armloop.h"

namespace armloop::controller {

class PlantWatch {
 public:
  explicit PlantWatch(std::uint64_t run_id) : run_id_(run_id) {}

  // A status sample of any participant, in arrival order. Returns why the run fails if it is the
  // run's plant saying FAILED ("the plant failed: " and its message); nullopt otherwise.
  std::optional<std::string> on_status(const msg::ParticipantStatus& status);
  // A participant's process is gone (StatusWatch::Gone: its name and instance). Returns why the
  // run fails if it is the run's plant and it neither said DONE nor a failure was reported before.
  std::optional<std::string> on_gone(const std::string& participant, std::uint64_t instance);

  bool seen() const { return seen_; }        // a plant's status arrived (of any run)
  bool running() const { return running_; }  // the run is under way: a plant said RUNNING for it
  bool done() const { return done_; }        // the run's plant said DONE: the run is over
  bool failed() const { return failed_; }    // a failure was reported (on_status, on_gone)
  bool stopped() const { return stopped_; }  // the run's plant was stopped on request (Ctrl-C)
  std::uint64_t instance() const { return instance_; }  // the run's plant; 0 before RUNNING

 private:
  std::uint64_t run_id_;
  std::uint64_t instance_ = 0;
  bool seen_ = false, running_ = false, done_ = false, failed_ = false, stopped_ = false;
};

}  // namespace armloop::controller
