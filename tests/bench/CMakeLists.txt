# Reference programs for scripts/bench (issue 8): the floors armloop's loops are measured against.
# Not tests and not installed: they contain nothing of armloop (common/percentile.h aside, the
# shared definition of a percentile), so that what they measure is the machine and the middleware.

# The OS floor: a bare absolute-clock_nanosleep loop.
add_executable(armloop-bench-os-floor os_floor.cc)
target_link_libraries(armloop-bench-os-floor PRIVATE CLI11::CLI11 armloop::common)
armloop_warnings(armloop-bench-os-floor)

# The middleware floor: armloop's lockstep exchange in plain Fast DDS.
set(floor_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(floor_outs ${floor_gen}/floor.cxx ${floor_gen}/floorPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${floor_outs} ${floor_gen}/floor.h ${floor_gen}/floorPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${floor_gen}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${floor_gen} ${CMAKE_CURRENT_SOURCE_DIR}/floor.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/floor.idl
  COMMENT "fastddsgen floor.idl"
  VERBATIM)
# Generated code is not ours: no strict warnings on it.
add_library(bench_floor_types STATIC ${floor_outs})
target_include_directories(bench_floor_types SYSTEM PUBLIC ${floor_gen})
target_link_libraries(bench_floor_types PUBLIC fastrtps fastcdr)
add_executable(armloop-bench-dds-floor dds_floor.cc)
target_link_libraries(armloop-bench-dds-floor PRIVATE bench_floor_types CLI11::CLI11 Threads::Threads)
armloop_warnings(armloop-bench-dds-floor)
