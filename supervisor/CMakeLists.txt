# Supervisor: scenarios, the in-process runner, metrics, records, figures, the launcher.

# Pure core: the whole run's configuration, the in-process runner, the recorder, metrics (no I/O,
# no DDS entities, no threads; the recorder takes the DDS message types as plain values).
armloop_library(supervisor_core
  SOURCES run_config.cc inprocess_runner.cc metrics.cc record_row.cc record_sink.cc
          step_recorder.cc fault_report.cc verdict.cc loop_stability.cc gain_check.cc
  HEADERS run_config.h loop_stability.h gain_check.h inprocess_runner.h metrics.h run_record.h record_row.h record_sink.h
          step_recorder.h
          fault_report.h expectations.h verdict.h run_timing.h
  PUBLIC_DEPS armloop::controller_config armloop::plant_config armloop::plant_loop
              armloop::run_contract armloop::dds_types
  PRIVATE_DEPS spdlog::spdlog)

# Files: run directories, reports, record diffs, sweeps.
armloop_library(supervisor_io
  SOURCES run_writer.cc record_stream.cc run_recover.cc run_summary.cc run_report.cc run_finish.cc
          step_progress.cc record_diff.cc sweep.cc worker_pool.cc inprocess_run.cc
  HEADERS run_writer.h record_stream.h run_recover.h run_summary.h run_report.h run_finish.h
          step_progress.h record_diff.h sweep.h worker_pool.h inprocess_run.h
  PUBLIC_DEPS supervisor_core
  PRIVATE_DEPS OpenSSL::Crypto spdlog::spdlog Threads::Threads)
target_compile_definitions(supervisor_io PRIVATE
  ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARMLOOP_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")

# The Fast DDS shared-memory files a run's killed processes leave: found and removed by the
# launcher (no DDS entity: file names, /proc and /dev/shm).
armloop_library(supervisor_shm SOURCES shm_cleanup.cc HEADERS shm_cleanup.h)

# Samples as text (armloop echo, top): pure.
armloop_library(sample_text SOURCES sample_text.cc HEADERS sample_text.h
                PUBLIC_DEPS armloop::dds_types PRIVATE_DEPS armloop::dds_runtime)

armloop_executable(armloop
  SOURCES armloop_main.cc launcher.cc monitor.cc
  DEPS supervisor_io supervisor_core supervisor_shm sample_text armloop::cli armloop::dds_runtime
       spdlog::spdlog)
target_compile_definitions(armloop PRIVATE
  ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARMLOOP_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
install(PROGRAMS plot_run.py compare_runs.py ablation_table.py reproduction_table.py plot_sweep.py plot_model.py summary_io.py torques_from_record.py DESTINATION ${CMAKE_INSTALL_DATADIR}/armloop)

# The supervisor as a DDS participant: publishes the scenario and events, records every step.
armloop_library(supervisor_dds
  SOURCES supervisor_node.cc supervisor_endpoints.cc peer_table.cc joint_owners.cc
  HEADERS supervisor_node.h supervisor_endpoints.h peer_table.h joint_owners.h
  PUBLIC_DEPS supervisor_io armloop::dds_runtime
  PRIVATE_DEPS spdlog::spdlog)

# A participant that sends bad commands (scripted corrupt_commands faults, the adversarial test).
armloop_executable(armloop-fault-injector
  SOURCES fault_injector_main.cc
  DEPS armloop::dds_runtime armloop::cli)

armloop_executable(armloop-supervisor
  SOURCES supervisor_main.cc
  DEPS supervisor_dds armloop::cli spdlog::spdlog)

# Benchmark of the in-process step path (scripts/bench). Not installed.
find_package(benchmark REQUIRED)
add_executable(armloop-bench-inprocess inprocess_benchmark.cc)
target_link_libraries(armloop-bench-inprocess PRIVATE supervisor_io supervisor_core
                      benchmark::benchmark)
target_compile_definitions(armloop-bench-inprocess PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armloop_warnings(armloop-bench-inprocess)

# The Python API (docs/python.md), for Debian's python3 (it has numpy; a python3 first on the
# PATH, a pyenv's, may not). Required where the tests are built (they run it); optional in a build
# without them (the container image builds the services only); off in the sanitizer presets (a
# sanitized module cannot load into an unsanitized interpreter).
option(ARMLOOP_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(ARMLOOP_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  if(ARMLOOP_BUILD_TESTS)
    find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG REQUIRED)
  else()
    find_package(Python 3 COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG)
  endif()
  if(pybind11_FOUND AND Python_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "armloop: no pybind11 or Python headers: the Python module is not built")
  endif()
endif()
