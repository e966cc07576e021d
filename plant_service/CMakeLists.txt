# Plant service: the pure plant core (no DDS, no threads, no I/O) and its tools.
armloop_library(plant_core
  SOURCES arm_params.cc arm_dynamics.cc plant.cc sensor.cc command_gate.cc safe_hold.cc
          divergence.cc
  HEADERS arm_params.h arm_dynamics.h plant.h sensor.h command_gate.h safe_hold.h divergence.h
  PUBLIC_DEPS armloop::common)

# Torque-file reading for open-loop replay (I/O: kept out of the core).
armloop_library(plant_replay
  SOURCES torque_csv.cc
  HEADERS torque_csv.h
  PUBLIC_DEPS armloop::common)

armloop_executable(armloop-plant-sim
  SOURCES plant_sim_main.cc
  DEPS plant_core plant_replay armloop::cli spdlog::spdlog)

# The plant's part of the run, resolved from the scenario (run_contract/).
armloop_library(plant_config
  SOURCES plant_config.cc
  HEADERS plant_config.h
  PUBLIC_DEPS plant_core armloop::run_contract)

# The plant's side of a run, pure (no DDS entities, no threads, no I/O): the lockstep barrier,
# the free-run clock, the loop's statistics, the gate's counts on the wire, and PlantLoop, which
# steps them with the arm in the order of the sync contract (docs/architecture.md).
armloop_library(plant_loop
  SOURCES lockstep_barrier.cc loop_statistics.cc rejection_counts.cc plant_loop.cc
  HEADERS lockstep_barrier.h freerun_clock.h loop_statistics.h rejection_counts.h plant_loop.h
  PUBLIC_DEPS plant_core plant_config armloop::dds_types)

# The plant as a DDS participant: its endpoints and the run over them (thin adapter over
# plant_loop; docs/architecture.md).
armloop_library(plant_node
  SOURCES plant_node.cc plant_endpoints.cc
  HEADERS plant_node.h plant_endpoints.h
  PUBLIC_DEPS plant_core armloop::dds_types
  PRIVATE_DEPS plant_loop armloop::dds_runtime armloop::run_contract_dds spdlog::spdlog)

armloop_executable(armloop-plant
  SOURCES plant_main.cc
  DEPS plant_node armloop::cli armloop::dds_runtime spdlog::spdlog)

# Benchmark of the dynamics against Orocos KDL (scripts/bench). Not installed.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
add_executable(armloop-bench-dynamics dynamics_benchmark.cc)
target_link_libraries(armloop-bench-dynamics PRIVATE plant_core benchmark::benchmark
                      ${orocos_kdl_LIBRARIES})
armloop_warnings(armloop-bench-dynamics)
