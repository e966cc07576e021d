# A project outside armloop that uses it as a package.
cmake_minimum_required(VERSION 3.25)
project(armloop_consumer LANGUAGES CXX)
find_package(armloop 0.1 REQUIRED)
add_executable(armloop_consumer main.cc)
target_link_libraries(armloop_consumer PRIVATE armloop::plant_core armloop::dds_types
                                               armloop::proto_types)
