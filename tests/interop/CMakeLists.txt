# A second DDS vendor (Eclipse Cyclone DDS, Debian's cyclonedds-dev) on armloop's topics: its own
# types from idl/armloop.idl by its own generator (idlc), its C API, none of armloop's code.
enable_language(C)
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET armloop_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/armloop.idl
              DEFAULT_EXTENSIBILITY final)
add_executable(cyclone_peer cyclone_peer.c)
target_link_libraries(cyclone_peer PRIVATE armloop_cyclone_types CycloneDDS::ddsc)
target_compile_options(cyclone_peer PRIVATE -Wall -Wextra -Werror)

set(interop_test bash ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR})
add_test(NAME interop_cyclone COMMAND ${interop_test} cyclone 78)
set_tests_properties(interop_cyclone PROPERTIES LABELS "distributed;interop" TIMEOUT 240
                     RUN_SERIAL TRUE)
add_test(NAME interop_stall COMMAND ${interop_test} stall 98)
set_tests_properties(interop_stall PROPERTIES LABELS "distributed;interop" TIMEOUT 240
                     RUN_SERIAL TRUE)
