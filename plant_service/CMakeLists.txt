# Plant service: the pure plant core (no DDS, no threads, no I/O) and its tools.
armloop_library(plant_core
  SOURCES arm_params.cc arm_dynamics.cc plant.cc sensor.cc
  HEADERS arm_params.h arm_dynamics.h plant.h sensor.h
  PUBLIC_DEPS armloop::common)

# Torque-file reading for open-loop replay (I/O: kept out of the core).
armloop_library(plant_replay
  SOURCES torque_csv.cc
  HEADERS torque_csv.h
  PUBLIC_DEPS armloop::common)

armloop_executable(armloop-plant-sim
  SOURCES plant_sim_main.cc
  DEPS plant_core plant_replay armloop::cli spdlog::spdlog)
