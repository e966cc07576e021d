# Vocabulary shared by every armloop component: joint-space types, typed errors, CLI conventions.
add_library(common INTERFACE)
add_library(armloop::common ALIAS common)
set_target_properties(common PROPERTIES EXPORT_NAME common)
target_include_directories(common INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/armloop>)
target_link_libraries(common INTERFACE Eigen3::Eigen)
target_compile_features(common INTERFACE cxx_std_17)
install(TARGETS common EXPORT armloopTargets)
install(FILES joint_vector.h errors.h percentile.h writer_guid.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/armloop/common)

# Input files read whole (scenarios, weight checkpoints, profiles): regular files, bounded size.
armloop_library(input_file SOURCES input_file.cc HEADERS input_file.h PUBLIC_DEPS common)

armloop_library(cli SOURCES cli.cc stop_signal.cc HEADERS cli.h stop_signal.h
                PUBLIC_DEPS CLI11::CLI11 common PRIVATE_DEPS spdlog::spdlog)

# Fast DDS runtime conventions shared by the services: participant and profiles, topics and QoS,
# status handshake. Thin: no control logic here.
armloop_library(dds_runtime
  SOURCES dds_participant.cc dds_topics.cc dds_status.cc matched_readers.cc
  HEADERS dds_participant.h dds_topics.h dds_status.h loop_listener.h matched_readers.h
  PUBLIC_DEPS armloop::dds_types common cli
  PRIVATE_DEPS input_file spdlog::spdlog)
target_compile_definitions(dds_runtime PRIVATE
  ARMLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARMLOOP_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
