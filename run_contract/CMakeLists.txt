# The run contract: what every process of a run agrees on, and the one code each of them resolves
# the scenario with. Below every service: it depends on common, the interface types and the arm's
# description (plant_core, pure), never on a service node or the supervisor
# (tests/tools/check_layering.sh).

# Pure: the scenario file and its field checks, the parameter tables (each scalar scenario
# parameter declared once; docs/scenario-parameters.md is generated from them), the reference, the
# run's basics. No DDS, no threads.
armloop_library(run_contract
  SOURCES field_check.cc scenario_file.cc param_table.cc reference.cc run_basics.cc
  HEADERS field_check.h scenario_file.h param_table.h run_params.h reference.h run_basics.h
          first_parse_error.h
  PUBLIC_DEPS armloop::common armloop::plant_core armloop::proto_types
  PRIVATE_DEPS armloop::input_file)

# The scenario over DDS: the supervisor publishes it, the plant and the controllers wait for it.
armloop_library(run_contract_dds
  SOURCES scenario_channel.cc
  HEADERS scenario_channel.h
  PUBLIC_DEPS run_contract armloop::dds_runtime)
