# Tests mirror the source layout: tests/<folder>/<component>_test.cc tests <folder>/<component>.
include(GoogleTest)

# Every unit test, so that a sanitizer build can build just these (scripts/test).
add_custom_target(unit_tests)

# armloop_test(<name> SOURCES ... DEPS ... [LABELS ...])
function(armloop_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  armloop_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  if("unit" IN_LIST ARG_LABELS)
    add_dependencies(unit_tests ${name})
  endif()
endfunction()

armloop_test(arm_params_test SOURCES plant_service/arm_params_test.cc
             DEPS armloop::plant_core LABELS unit)
armloop_test(arm_dynamics_test SOURCES plant_service/arm_dynamics_test.cc
             DEPS armloop::plant_core LABELS unit)
# Cross-check of the closed-form dynamics against Orocos KDL (Debian's liborocos-kdl-dev).
find_package(orocos_kdl REQUIRED)
armloop_test(arm_dynamics_kdl_test SOURCES plant_service/arm_dynamics_kdl_test.cc
             DEPS armloop::plant_core ${orocos_kdl_LIBRARIES} LABELS unit)
armloop_test(plant_test SOURCES plant_service/plant_test.cc DEPS armloop::plant_core LABELS unit)
armloop_test(divergence_test SOURCES plant_service/divergence_test.cc DEPS armloop::plant_core
             LABELS unit)
armloop_test(torque_csv_test SOURCES plant_service/torque_csv_test.cc
             DEPS armloop::plant_replay LABELS unit)
armloop_test(dds_types_test SOURCES idl/dds_types_test.cc DEPS armloop::dds_types armloop::common
             LABELS unit)
armloop_test(proto_types_test SOURCES idl/proto_types_test.cc DEPS armloop::proto_types
             LABELS unit)
armloop_test(cli_test SOURCES common/cli_test.cc DEPS armloop::cli LABELS unit)
armloop_test(matched_readers_test SOURCES common/matched_readers_test.cc DEPS armloop::dds_runtime
             LABELS unit)
armloop_test(dds_topics_test SOURCES common/dds_topics_test.cc DEPS armloop::dds_runtime
             LABELS unit)
armloop_test(command_gate_test SOURCES plant_service/command_gate_test.cc
             DEPS armloop::plant_core LABELS unit)
armloop_test(safe_hold_test SOURCES plant_service/safe_hold_test.cc
             DEPS armloop::plant_core LABELS unit)
armloop_test(lockstep_barrier_test SOURCES plant_service/lockstep_barrier_test.cc
             DEPS armloop::plant_loop LABELS unit)
armloop_test(plant_loop_test SOURCES plant_service/plant_loop_test.cc
             DEPS armloop::plant_loop LABELS unit)
armloop_test(freerun_clock_test SOURCES plant_service/freerun_clock_test.cc
             DEPS armloop::plant_loop LABELS unit)
armloop_test(plant_config_test SOURCES plant_service/plant_config_test.cc
             DEPS armloop::plant_config LABELS unit)
armloop_test(scenario_file_test SOURCES run_contract/scenario_file_test.cc
             DEPS armloop::run_contract LABELS unit)
armloop_test(run_basics_test SOURCES run_contract/run_basics_test.cc
             DEPS armloop::run_contract LABELS unit)
# Scenario parameters declared once (run_contract/param_table.h): every table against
# idl/scenario.proto, the reads, the one message format. docs/scenario-parameters.md is what
# armloop-scenario-params generates from the tables (--write FILE regenerates it); the lint test
# fails while the committed page differs.
armloop_test(param_table_test SOURCES run_contract/param_table_test.cc
             DEPS armloop::supervisor_core LABELS unit)
add_executable(armloop-scenario-params run_contract/scenario_params_main.cc)
target_link_libraries(armloop-scenario-params PRIVATE armloop::supervisor_core)
armloop_warnings(armloop-scenario-params)
add_dependencies(unit_tests armloop-scenario-params)
add_test(NAME scenario_parameters_doc
         COMMAND armloop-scenario-params --check ${PROJECT_SOURCE_DIR}/docs/scenario-parameters.md)
set_tests_properties(scenario_parameters_doc PROPERTIES LABELS "lint" TIMEOUT 60)
armloop_test(loop_statistics_test SOURCES plant_service/loop_statistics_test.cc
             DEPS armloop::plant_loop LABELS unit)

armloop_test(run_config_test SOURCES supervisor/run_config_test.cc
             DEPS armloop::supervisor_io LABELS unit)
armloop_test(loop_stability_test SOURCES supervisor/loop_stability_test.cc
             DEPS armloop::supervisor_core LABELS unit)
armloop_test(gain_check_test SOURCES supervisor/gain_check_test.cc
             DEPS armloop::supervisor_io LABELS unit)
target_compile_definitions(gain_check_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armloop_test(inprocess_runner_test SOURCES supervisor/inprocess_runner_test.cc
             DEPS armloop::supervisor_io LABELS unit)
armloop_test(metrics_test SOURCES supervisor/metrics_test.cc DEPS armloop::supervisor_core
             LABELS unit)
armloop_test(verdict_test SOURCES supervisor/verdict_test.cc DEPS armloop::supervisor_core
             LABELS unit)
armloop_test(fault_report_test SOURCES supervisor/fault_report_test.cc
             DEPS armloop::supervisor_core LABELS unit)
armloop_test(step_recorder_test SOURCES supervisor/step_recorder_test.cc
             common/allocation_counter.cc DEPS armloop::supervisor_core LABELS unit)
armloop_test(record_stream_test SOURCES supervisor/record_stream_test.cc
             common/allocation_counter.cc DEPS armloop::supervisor_io LABELS unit)
armloop_test(peer_table_test SOURCES supervisor/peer_table_test.cc
             DEPS armloop::supervisor_dds LABELS unit)
armloop_test(joint_owners_test SOURCES supervisor/joint_owners_test.cc
             DEPS armloop::supervisor_dds LABELS unit)
armloop_test(shm_cleanup_test SOURCES supervisor/shm_cleanup_test.cc
             DEPS armloop::supervisor_shm LABELS unit)
armloop_test(shipped_scenarios_test SOURCES supervisor/shipped_scenarios_test.cc
             DEPS armloop::supervisor_io LABELS regression)
target_compile_definitions(shipped_scenarios_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armloop_test(learning_goal_test SOURCES supervisor/learning_goal_test.cc
             DEPS armloop::supervisor_io LABELS regression)
target_compile_definitions(learning_goal_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armloop_test(payload_grid_test SOURCES supervisor/payload_grid_test.cc
             DEPS armloop::supervisor_io LABELS regression)
target_compile_definitions(payload_grid_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armloop_test(feedforward_goal_test SOURCES supervisor/feedforward_goal_test.cc
             DEPS armloop::supervisor_io LABELS regression)
target_compile_definitions(feedforward_goal_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(run_config_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(inprocess_runner_test PRIVATE ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

armloop_test(two_layer_network_test SOURCES controller_service/two_layer_network_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(sliding_mode_test SOURCES controller_service/sliding_mode_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(network_inputs_test SOURCES controller_service/network_inputs_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(pid_law_test SOURCES controller_service/pid_law_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(pid_gains_test SOURCES controller_service/pid_gains_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(neuro_pid_test SOURCES controller_service/neuro_pid_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(fixed_pid_test SOURCES controller_service/fixed_pid_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(acceleration_model_test SOURCES controller_service/acceleration_model_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(neuro_ff_test SOURCES controller_service/neuro_ff_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(state_archive_test SOURCES controller_service/state_archive_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(computed_torque_test SOURCES controller_service/computed_torque_test.cc
             DEPS armloop::controller_core LABELS unit)
armloop_test(controller_config_test SOURCES controller_service/controller_config_test.cc
             DEPS armloop::controller_config LABELS unit)
armloop_test(weights_io_test SOURCES controller_service/weights_io_test.cc
             DEPS armloop::controller_config LABELS unit)
# The controller node's protocol, pure; allocation_counter.cc counts operator new in the binary.
armloop_test(step_responder_test SOURCES controller_service/step_responder_test.cc
             common/allocation_counter.cc DEPS armloop::controller_config LABELS unit)
armloop_test(checkpoint_keeper_test SOURCES controller_service/checkpoint_keeper_test.cc
             common/allocation_counter.cc DEPS armloop::controller_config LABELS unit)
armloop_test(command_faults_test SOURCES controller_service/command_faults_test.cc
             common/allocation_counter.cc DEPS armloop::controller_config LABELS unit)
armloop_test(plant_watch_test SOURCES controller_service/plant_watch_test.cc
             DEPS armloop::controller_config LABELS unit)

add_test(NAME plant_sim_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plant_service/plant_sim_cli_test.sh
                 $<TARGET_FILE:armloop-plant-sim>)
set_tests_properties(plant_sim_cli PROPERTIES LABELS "tool" TIMEOUT 60)

add_test(NAME torque_replay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/torque_replay_test.sh
                 $<TARGET_FILE:armloop> $<TARGET_FILE:armloop-plant-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(torque_replay PROPERTIES LABELS "tool" TIMEOUT 120)

add_test(NAME setup_sets
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/setup_sets_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(setup_sets PROPERTIES LABELS "tool" TIMEOUT 60)

add_test(NAME compose_wrapper
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/containers/compose_wrapper_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(compose_wrapper PROPERTIES LABELS "tool" TIMEOUT 60)

add_test(NAME plot_scripts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/plot_scripts_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_scripts PROPERTIES LABELS "tool" TIMEOUT 120)
add_test(NAME table_scripts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/table_scripts_test.sh
                 $<TARGET_FILE:armloop> ${PROJECT_SOURCE_DIR})
set_tests_properties(table_scripts PROPERTIES LABELS "tool" TIMEOUT 120)

# summary.json's schema (idl/summary.proto): the typed summary, and every key a script or test
# script reads from a summary.json is a key path of the schema.
armloop_test(sample_text_test SOURCES supervisor/sample_text_test.cc DEPS armloop::sample_text
             LABELS unit)
armloop_test(run_writer_test SOURCES supervisor/run_writer_test.cc DEPS armloop::supervisor_io
             LABELS unit)
armloop_test(run_summary_test SOURCES supervisor/run_summary_test.cc
             DEPS armloop::supervisor_io LABELS unit)
add_executable(summary_key_paths supervisor/summary_key_paths_main.cc)
target_link_libraries(summary_key_paths PRIVATE armloop::supervisor_io)
armloop_warnings(summary_key_paths)
add_dependencies(unit_tests summary_key_paths)
add_test(NAME summary_keys
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/summary_keys_test.py
                 $<TARGET_FILE:summary_key_paths> ${PROJECT_SOURCE_DIR})
set_tests_properties(summary_keys PROPERTIES LABELS "lint" TIMEOUT 60)

# The Python API (supervisor/python, docs/python.md): pytest on Debian's python3 with the built
# package; its distributed runs on a domain of their own, serial as the other distributed suites.
# Not where the module is not built (the sanitizer presets, ARMLOOP_BUILD_PYTHON=OFF).
if(TARGET _armloop)
  add_test(NAME python_api
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/python)
  set_tests_properties(python_api PROPERTIES LABELS "python;distributed" TIMEOUT 600
    RUN_SERIAL TRUE ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ARMLOOP_BIN=$<TARGET_FILE:armloop>;ARMLOOP_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARMLOOP_TEST_DOMAIN=133")
endif()

# find_package(armloop) from an installed tree, by a tiny consumer project.
if(TARGET _armloop)
  set(python_installed ON)
else()
  set(python_installed OFF)
endif()
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer_test.sh
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 ${python_installed})
set_tests_properties(install_consumer PROPERTIES LABELS "install" TIMEOUT 600 RUN_SERIAL TRUE)

# Formatting: every C++ file of the project matches .clang-format.
add_test(NAME clang_format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(clang_format PROPERTIES LABELS "lint" TIMEOUT 120)
# The dependency rules of docs/architecture.md: no upward include, no service target linking a
# supervisor target, the plant linking no controller, the run contract below every service.
add_test(NAME layering
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layering.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS "lint" TIMEOUT 300)


# The distributed run: real processes over Fast DDS on loopback, one domain id per test.
set(distributed_test bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/distributed_test.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set(identity_nominal nominal nominal-normalized nominal-fixed_pid-w10 nominal-computed_torque nominal-neuro_ff)
set(identity_mismatch mismatch mismatch-normalized mismatch-computed_torque)
set(identity_payload payload payload-normalized payload-fixed_pid payload-computed_torque payload-neuro_ff)
set(identity_generalization generalization generalization-normalized generalization-neuro_ff)
set(identity_noisy noisy noisy-normalized noisy-computed_torque)
set(identity_nlink arm3-payload-normalized arm3-payload-fixed_pid arm3-payload-neuro_ff
    arm6-geared-payload-fixed_pid arm6-geared-payload-normalized)
set(domain 60)
foreach(family nominal mismatch payload generalization noisy nlink)
  add_test(NAME distributed_lockstep_identity_${family}
           COMMAND ${distributed_test} identity ${domain} ${identity_${family}})
  set_tests_properties(distributed_lockstep_identity_${family} PROPERTIES LABELS "distributed"
                       TIMEOUT 300)
  math(EXPR domain "${domain} + 1")
endforeach()
add_test(NAME distributed_freerun COMMAND ${distributed_test} freerun 70)
# Free runs keep the wall clock: they assert completeness and timing, so nothing runs beside them.
set_tests_properties(distributed_freerun PROPERTIES RUN_SERIAL TRUE)
add_test(NAME distributed_missing_controller COMMAND ${distributed_test} missing_controller 71)
add_test(NAME distributed_missing_controller_6_links
         COMMAND ${distributed_test} missing_controller 75 arm6-payload-fixed_pid 4)
add_test(NAME distributed_two_domains COMMAND ${distributed_test} two_domains 72 73)
# A diverging arm stops at once in every mode: exit 3, verdict diverged, joint and step named.
add_test(NAME distributed_diverged COMMAND ${distributed_test} diverged 77)
add_test(NAME distributed_sigint COMMAND ${distributed_test} sigint 74)
add_test(NAME distributed_cli COMMAND ${distributed_test} cli)
add_test(NAME distributed_monitor COMMAND ${distributed_test} monitor 76)
# Fault suites (docs/faults.md): processes killed by PID, detection, safe hold, resume. Serial:
# free-run detection is 3 periods (6 ms), which a parallel build or test next to it would
# stretch into false losses.
set(faults_test bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/faults_test.sh
    ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME faults_kill_freerun COMMAND ${faults_test} kill_freerun 87 42 4 5)  # 20 kills
# The same at 100 Hz, for ThreadSanitizer builds (scripts/test), whose DDS is too slow for the
# 3-period detection at 500 Hz (1956 missed periods in 5750 there); 6 kills.
add_test(NAME faults_kill_freerun_100hz COMMAND ${faults_test} kill_freerun 96 7 2 3 0.01)
add_test(NAME faults_kill_lockstep COMMAND ${faults_test} kill_lockstep 88)
add_test(NAME faults_drop_window COMMAND ${faults_test} drop_window 89)
# The README's fault demo with the restart after 0.1-2 s, quiet and beside two busy loops.
add_test(NAME faults_restart_delays COMMAND ${faults_test} restart_delays 94 0)
add_test(NAME faults_restart_delays_loaded COMMAND ${faults_test} restart_delays 95 1)
add_test(NAME faults_plant_kill COMMAND ${faults_test} plant_kill 90)
add_test(NAME faults_supervisor_kill COMMAND ${faults_test} supervisor_kill 91)
add_test(NAME faults_plant_restart COMMAND ${faults_test} plant_restart 92)
# Over shared memory, processes killed by SIGKILL: the launcher leaves no Fast DDS file in
# /dev/shm (a private one where a mount namespace may be made).
add_test(NAME faults_shm_clean COMMAND ${faults_test} shm_clean 97)
# kill -9 of the supervisor at 20, 50 and 80 % of a lockstep run: the streamed record.pb,
# recovered (`armloop recover`), holds every step up to 1 s before the kill, as in-process.
add_test(NAME faults_supervisor_kill_record COMMAND ${faults_test} supervisor_kill_record 113)
set_tests_properties(faults_kill_freerun faults_kill_freerun_100hz faults_kill_lockstep faults_drop_window
                     faults_restart_delays faults_restart_delays_loaded faults_plant_kill
                     faults_supervisor_kill faults_plant_restart faults_shm_clean
                     faults_supervisor_kill_record PROPERTIES LABELS "distributed;faults" TIMEOUT 240 RUN_SERIAL TRUE)
# 10^4 bad commands from a separate participant during a 40 s lockstep run: none applied (the
# record is the in-process one), each counted under its reason.
# The supervisor's memory does not grow with the run (issue 17, item 3): peak RSS of a 60 s
# lockstep run within 30 MB and within 2 MB of a 4.8 s run's (scripts/bench-record). Memory, not
# time: a loaded machine does not change it.
add_test(NAME record_memory COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/bench-record
         --build ${PROJECT_BINARY_DIR} --domain 114 --check 30)
set_tests_properties(record_memory PROPERTIES LABELS "distributed" TIMEOUT 300)
add_test(NAME distributed_adversarial COMMAND ${distributed_test} adversarial 93)
# An outside participant of the test's own (Fast DDS's API and defaults, the wire types only:
# tests/outside) present before a lockstep run answers joint 1's states first: it never owns the
# joint (the record is the in-process one) and the verdict names its writer's GUID.
add_subdirectory(interop)
add_executable(outside_participant outside/outside_participant.cc)
target_link_libraries(outside_participant PRIVATE armloop::dds_types)
armloop_warnings(outside_participant)
add_test(NAME distributed_outside_first COMMAND ${distributed_test} outside_first 79)
add_test(NAME distributed_impostor_plant COMMAND ${distributed_test} impostor_plant 120)
set_tests_properties(distributed_impostor_plant PROPERTIES LABELS "distributed" TIMEOUT 180)
set_tests_properties(distributed_outside_first PROPERTIES LABELS "distributed;faults" TIMEOUT 180
                     RUN_SERIAL TRUE)
set_tests_properties(distributed_adversarial PROPERTIES LABELS "distributed;faults" TIMEOUT 240
                     RUN_SERIAL TRUE)
set_tests_properties(distributed_monitor PROPERTIES LABELS "distributed" TIMEOUT 120 RUN_SERIAL TRUE)
add_test(NAME bad_scenarios
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/bad_scenarios_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(bad_scenarios PROPERTIES LABELS "tool" TIMEOUT 120)
# Hostile files made at test time (a FIFO, a symlink to /dev/zero, a sparse 3 GiB file) as the
# scenario, as a weight checkpoint and as --profile, and bad --seed values: each exit 2 naming the
# file or flag, nothing started (counted with strace where it may trace).
add_test(NAME bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/bad_input_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(bad_input PROPERTIES LABELS "tool" TIMEOUT 180)
add_test(NAME tools_diff_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/tools_test.sh
                 $<TARGET_FILE:armloop> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_diff_sweep PROPERTIES LABELS "tool" TIMEOUT 120)
set_tests_properties(distributed_cli PROPERTIES LABELS "tool" TIMEOUT 60)
set_tests_properties(distributed_freerun distributed_missing_controller
                     distributed_missing_controller_6_links distributed_two_domains distributed_diverged
                     PROPERTIES LABELS "distributed" TIMEOUT 120)
# It compares /dev/shm before and after: nothing else may run meanwhile.
set_tests_properties(distributed_sigint PROPERTIES LABELS "distributed" TIMEOUT 120 RUN_SERIAL TRUE)
add_subdirectory(hosts)
add_subdirectory(bench)
add_subdirectory(containers)
