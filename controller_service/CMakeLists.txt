# Controller service: the per-joint controller cores (pure: no DDS, no threads, no I/O).
armloop_library(controller_core
  SOURCES pid_gains.cc network_inputs.cc neuro_pid_params.cc neuro_pid.cc fixed_pid.cc
          computed_torque.cc acceleration_model.cc neuro_ff_params.cc neuro_ff.cc
  HEADERS joint_controller.h pid_gains.h pid_law.h sliding_mode.h two_layer_network.h
          network_inputs.h neuro_pid_params.h neuro_pid.h fixed_pid.h computed_torque.h
          state_archive.h acceleration_model.h neuro_ff_params.h neuro_ff.h
  PUBLIC_DEPS armloop::common armloop::plant_core)

# A joint's part of the run, resolved from the scenario (run_contract/), and its controller built
# from it: the weight checkpoints it loads and saves, and the inputs it reads at each step. And the
# controller node's protocol, pure (no DDS entities, threads or I/O; the DDS message types as plain
# values): the answer to a state, the checkpoints and the resume point, the scripted command
# faults, what the plant's status says.
armloop_library(controller_config
  SOURCES controller_config.cc controller_factory.cc controller_setup.cc weights_io.cc
          joint_inputs.cc step_responder.cc checkpoint_keeper.cc command_faults.cc plant_watch.cc
  HEADERS controller_config.h controller_factory.h controller_setup.h weights_io.h joint_inputs.h
          step_responder.h checkpoint_keeper.h command_faults.h plant_watch.h
  PUBLIC_DEPS controller_core armloop::run_contract armloop::proto_types armloop::dds_types
  PRIVATE_DEPS armloop::input_file)

# One joint's controller as a DDS participant (thin adapter over controller_core).
armloop_library(controller_node
  SOURCES controller_node.cc
  HEADERS controller_node.h
  PUBLIC_DEPS controller_core
  PRIVATE_DEPS controller_config armloop::dds_runtime armloop::run_contract_dds spdlog::spdlog)

armloop_executable(armloop-controller
  SOURCES controller_main.cc
  DEPS controller_node armloop::cli armloop::dds_runtime spdlog::spdlog)
