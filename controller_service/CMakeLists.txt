# Controller service: the per-joint controller cores (pure: no DDS, no threads, no I/O).
armloop_library(controller_core
  SOURCES pid_gains.cc network_inputs.cc neuro_pid_params.cc neuro_pid.cc fixed_pid.cc
          computed_torque.cc
  HEADERS joint_controller.h pid_gains.h pid_law.h sliding_mode.h two_layer_network.h
          network_inputs.h neuro_pid_params.h neuro_pid.h fixed_pid.h computed_torque.h
          state_archive.h
  PUBLIC_DEPS armloop::common armloop::plant_core)

# One joint's controller as a DDS participant (thin adapter over controller_core).
armloop_library(controller_node
  SOURCES controller_node.cc
  HEADERS controller_node.h
  PUBLIC_DEPS controller_core
  PRIVATE_DEPS armloop::dds_runtime armloop::supervisor_dds spdlog::spdlog)

armloop_executable(armloop-controller
  SOURCES controller_main.cc
  DEPS controller_node armloop::cli armloop::dds_runtime spdlog::spdlog)
