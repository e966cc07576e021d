cmake_minimum_required(VERSION 3.25)
project(armloop VERSION 0.1.0 DESCRIPTION "DDS controller-in-the-loop bench for robot manipulators"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ARMLOOP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ARMLOOP_WARNINGS_AS_ERRORS "Treat warnings in project code as errors" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(ArmloopTargets)

# Every dependency comes from Debian 12's packages (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(plant_service)
add_subdirectory(run_contract)
add_subdirectory(controller_service)
add_subdirectory(supervisor)
install(DIRECTORY config/dds DESTINATION ${CMAKE_INSTALL_DATADIR}/armloop)

if(ARMLOOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# --- install + export so that find_package(armloop) works --------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT armloopTargets NAMESPACE armloop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armloop)
configure_package_config_file(cmake/armloopConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/armloopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armloop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/armloopConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/armloopConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/armloopConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armloop)
