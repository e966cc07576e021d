// armloop-bench-inprocess (Google Benchmark): what one 2 ms step costs in-process, and whether
// the step path allocates. scripts/bench runs it (issue 8, docs/performance.md).
//
//   PlantStep           one RK4 step of the paper's two-link arm (plant::Plant::step)
//   ControllerStep/v    one joint controller step: forward passes of both networks, the model's
//                       Jacobian (eqs. 9-11), both sliding-mode updates (13-18), the PID (3);
//                       v = 0: the paper's variant, 1: normalized
//   ClosedLoopStep      one step of the whole loop as run_inprocess does it, without the record:
//                       events, sensor, reference, both controllers, torque limit, RK4
//   PayloadScenario     the 4.8 s payload scenario through run_inprocess (record included, no
//                       sensitivity probe), per run; counters give ns per step and the real-time
//                       factor (simulated time / wall time)
//
// Every benchmark counts heap allocations in its timed loop (operator new is replaced in this
// binary), reported as allocs_per_step: the goal of the step path is 0.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>

#include "controller_service/controller_setup.h"
#include "controller_service/joint_inputs.h"
#include "controller_service/neuro_pid.h"
#include "plant_service/plant.h"
#include "plant_service/sensor.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/record_row.h"
#include "supervisor/run_config.h"

namespace {

std::atomic<std::uint64_t> g_allocations{0};

}  // namespace

// The allocation counter: every operator new of this binary goes through here. GCC sees these
// replacements inlined into one another and takes free() after operator new for a mismatch;
// they are the matching pair by construction.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using armloop::JointVector;
namespace sup = armloop::supervisor;
namespace ctl = armloop::controller;

const std::string kPayloadScenario =
    std::string(ARMLOOP_SOURCE_DIR) + "/supervisor/scenarios/payload.textproto";
const std::string kPayloadNormalizedScenario =
    std::string(ARMLOOP_SOURCE_DIR) + "/supervisor/scenarios/payload-normalized.textproto";

// Allocations per iteration of the timed loop, from the counter before and after it.
void report_allocations(benchmark::State& st, std::uint64_t before, double steps_per_iteration) {
  const double allocs = static_cast<double>(g_allocations.load() - before);
  st.counters["allocs_per_step"] =
      allocs / (static_cast<double>(st.iterations()) * steps_per_iteration);
}

void PlantStep(benchmark::State& st) {
  const sup::RunConfig cfg = sup::load_scenario(kPayloadScenario);
  armloop::plant::Plant plant(cfg.arm, cfg.plant.q0, cfg.plant.qdot0, cfg.plant.initial_payload_kg);
  JointVector tau(cfg.joint_count());
  tau << 30.0, 5.0;
  const std::uint64_t before = g_allocations.load();
  for (auto _ : st) {
    plant.step(tau);
    benchmark::DoNotOptimize(plant.state().q.data());
  }
  report_allocations(st, before, 1.0);
}

void ControllerStep(benchmark::State& st) {
  // Joint 1's controller of the payload scenario, as the paper has it or normalized.
  const sup::RunConfig cfg =
      sup::load_scenario(st.range(0) == 0 ? kPayloadScenario : kPayloadNormalizedScenario);
  ctl::NeuroPid c(cfg.controllers.at(0).neuro);
  ctl::JointInput in;
  // A slow sinusoid near the reference: learning stays active, nothing saturates.
  double t = 0.0;
  const std::uint64_t before = g_allocations.load();
  for (auto _ : st) {
    in.q = 0.5 * std::sin(t);
    in.qdot = 0.5 * std::cos(t);
    in.q_d = 0.5 * std::sin(t + 0.01);
    in.q_d_next = 0.5 * std::sin(t + 0.012);
    ++in.step;
    t += 0.002;
    const ctl::JointOutput out = c.step(in);
    benchmark::DoNotOptimize(out.u);
  }
  report_allocations(st, before, 1.0);
  st.SetLabel(c.name());
}

void ClosedLoopStep(benchmark::State& st) {
  const sup::RunConfig cfg = sup::load_scenario(kPayloadScenario);
  sup::ControllerSet controllers = armloop::controller::build_controllers(cfg, cfg.controllers);
  const int n = cfg.joint_count();
  armloop::plant::Plant plant(cfg.arm, cfg.plant.q0, cfg.plant.qdot0, cfg.plant.initial_payload_kg);
  armloop::plant::Sensor sensor({cfg.plant.measurement.q_noise_rad,
                                 cfg.plant.measurement.qdot_noise_rad_s,
                                 cfg.plant.measurement.q_quantum_rad, cfg.seed});
  ctl::ArmSignals arm;
  JointVector q_d_next, tau(n);
  std::uint64_t k = 0;
  const std::uint64_t before = g_allocations.load();
  for (auto _ : st) {
    // The scenario's reference repeats: wrap k so that a long benchmark stays on the trajectory.
    const std::uint64_t ks = k++ % cfg.steps;
    const armloop::plant::PlantState& s = plant.state();
    sensor.measure(s.q, s.qdot, arm.q, arm.qdot);
    armloop::controller::sample_reference(cfg, ks, arm, q_d_next);
    for (int i = 0; i < n; ++i) {
      const ctl::JointOutput out = controllers[static_cast<std::size_t>(i)]->step(
          armloop::controller::joint_input(ks, i, arm, q_d_next));
      tau[i] = cfg.applied_torque(i, out.u);
    }
    plant.step(tau);
  }
  report_allocations(st, before, 1.0);
}

void PayloadScenario(benchmark::State& st) {
  const sup::RunConfig cfg = sup::load_scenario(kPayloadScenario);
  sup::InProcessOptions options;
  options.true_sensitivity = false;
  sup::RunRecord record;
  std::uint64_t allocations = 0;
  for (auto _ : st) {
    st.PauseTiming();
    sup::ControllerSet controllers = armloop::controller::build_controllers(cfg, cfg.controllers);
    st.ResumeTiming();
    const std::uint64_t before = g_allocations.load();
    sup::run_inprocess(cfg, controllers, record, options);
    allocations += g_allocations.load() - before;
    benchmark::DoNotOptimize(record.joints.data());
  }
  const double steps = static_cast<double>(cfg.steps);
  st.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * steps * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(st.iterations()) * steps * cfg.dt(), benchmark::Counter::kIsRate);
  // The record's storage is reserved once per run: this counts the run's setup, spread over its
  // steps, not allocations of the step itself (ClosedLoopStep measures those).
  st.counters["allocs_per_step"] =
      static_cast<double>(allocations) / (static_cast<double>(st.iterations()) * steps);
  st.counters["steps"] = steps;
}

}  // namespace

BENCHMARK(PlantStep);
BENCHMARK(ControllerStep)->Arg(0)->Arg(1);
BENCHMARK(ClosedLoopStep);
BENCHMARK(PayloadScenario)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
