#include "supervisor/inprocess_runner.h"

#include <algorithm>
#include <cmath>

#include "controller_service/joint_inputs.h"
#include "supervisor/record_row.h"

#include "plant_service/plant.h"
#include "plant_service/sensor.h"

namespace armloop::supervisor {

void run_inprocess(const RunConfig& cfg, ControllerSet& controllers, RunRecord& record,
                   const InProcessOptions& options) {
  const int n = cfg.joint_count();
  const double dt = cfg.dt();
  plant::Plant plant(cfg.arm, cfg.plant.q0, cfg.plant.qdot0, cfg.plant.initial_payload_kg);
  plant::Sensor sensor({cfg.plant.measurement.q_noise_rad, cfg.plant.measurement.qdot_noise_rad_s,
                        cfg.plant.measurement.q_quantum_rad, cfg.seed});

  record = RunRecord{};
  record.joint_count = n;
  record.steps_expected = cfg.steps;
  record.steps.reserve(cfg.steps);
  record.joints.reserve(cfg.steps * static_cast<std::size_t>(n));
  for (const auto& c : controllers) record.controller.push_back(c->name());

  controller::ArmSignals arm;
  JointVector q_d_next, tau(n);
  std::size_t next_event = 0;
  const std::uint64_t progress_every = std::max<std::uint64_t>(1, cfg.steps / 10);

  for (std::uint64_t k = 0; k < cfg.steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    while (next_event < cfg.plant.events.size() && cfg.plant.events[next_event].step == k) {
      const EventSpec& e = cfg.plant.events[next_event++];
      if (e.kind == EventSpec::Kind::kPayload) plant.set_payload(e.value);
      record.events.push_back({k, t, "payload", e.value, 0});
    }
    const plant::PlantState& state = plant.state();
    // A state out of bounds stops the run at once, as the plant does (plant_loop.h): the record
    // ends at step k − 1, the last one whose torque the state answers.
    if (const auto d =
            plant::find_divergence(cfg.plant.divergence, n, state.q.data(), state.qdot.data(), k)) {
      record.divergence = d;
      break;
    }
    sensor.measure(state.q, state.qdot, arm.q, arm.qdot);
    controller::sample_reference(cfg, k, arm, q_d_next);

    record.steps.push_back({k, t, state.payload_kg});
    for (int i = 0; i < n; ++i) {
      const controller::JointOutput out = controllers[static_cast<std::size_t>(i)]->step(
          controller::joint_input(k, i, arm, q_d_next));
      tau[i] = cfg.applied_torque(i, out.u);
      record.joints.push_back(
          joint_row(state.q[i], state.qdot[i], arm.q[i], arm.qdot[i], arm.q_d[i], tau[i], out));
    }
    if (options.true_sensitivity) {
      // ∂q_i(k+1)/∂u_i(k) of the true plant, central difference with ±1 N·m (q(k+1) is smooth in
      // u over one step, so the step size hardly matters; 1 N·m keeps round-off far below it).
      const std::size_t base = record.joints.size() - static_cast<std::size_t>(n);
      for (int i = 0; i < n; ++i) {
        plant::Plant plus = plant, minus = plant;
        JointVector tp = tau, tm = tau;
        tp[i] += 1.0;
        tm[i] -= 1.0;
        plus.step(tp);
        minus.step(tm);
        record.joints[base + static_cast<std::size_t>(i)].sens_true =
            (plus.state().q[i] - minus.state().q[i]) / 2.0;
      }
    }
    plant.step(tau);
    if (options.progress && (k + 1) % progress_every == 0) options.progress(k + 1);
  }
  if (!record.divergence) {  // the final state N, as the recorder checks it
    record.divergence = plant::find_divergence(cfg.plant.divergence, n, plant.state().q.data(),
                                               plant.state().qdot.data(), cfg.steps);
  }
  for (const auto& c : controllers) record.guard_events.push_back(c->guard_events());
}

}  // namespace armloop::supervisor
