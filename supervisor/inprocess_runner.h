// The reference loop: plant and every joint's controller stepped in one process, in lockstep.
// Every distributed run must reproduce its record bit for bit.
//
// Per step k: apply the events of step k; measure (Sensor); each controller i reads its own
// joint's measured q_i(k), q̇_i(k), q_d,i(k), q_d,i(k+1) and returns u_i(k); clamp to the torque
// limit; record; advance the plant one RK4 step. A state out of the divergence bounds
// (plant_service/divergence.h) ends the run before its step: record.divergence names it. As an
// analysis-only diagnostic it also computes the plant's true ∂q_i(k+1)/∂u_i(k) by a central
// difference on a copy of the plant.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "controller_service/controller_setup.h"
#include "controller_service/joint_controller.h"
#include "supervisor/run_config.h"
#include "supervisor/run_record.h"

namespace armloop::supervisor {

using controller::ControllerSet;

struct InProcessOptions {
  bool true_sensitivity = true;                      // the finite-difference diagnostic
  std::function<void(std::uint64_t step)> progress;  // called every 10 % (may be empty)
};

// Runs cfg.steps steps. `controllers` has one entry per joint. Fills `record`.
void run_inprocess(const RunConfig& cfg, ControllerSet& controllers, RunRecord& record,
                   const InProcessOptions& options = {});

}  // namespace armloop::supervisor
