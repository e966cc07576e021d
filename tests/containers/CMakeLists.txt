# The four-process bench in containers (issue 7, tests/containers/containers_test.sh): Docker (a
# dockerd the test starts) with docker-compose, on one network, with each controller on its own
# segment (2 joints, and 6 from docker/compose-joints), on the host's network, and with a
# discovery server; then podman with podman-compose.
# Needs root (CI has it); skipped (exit 77) otherwise. Serial and apart from the other suites
# (scripts/test runs the label last, on its own): the image build takes both cores, and the engines
# change the host. DDS domains 40-45
# (44 on the host's network).
set(containers_test bash ${CMAKE_CURRENT_SOURCE_DIR}/containers_test.sh)
add_test(NAME containers_docker
         COMMAND ${containers_test} docker ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 40)
add_test(NAME containers_docker_segments
         COMMAND ${containers_test} docker ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 41 segments)
add_test(NAME containers_docker_arm6
         COMMAND ${containers_test} docker ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 45 arm6)
add_test(NAME containers_docker_host_network
         COMMAND ${containers_test} docker ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 44 host-network)
add_test(NAME containers_docker_discovery
         COMMAND ${containers_test} docker ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 42 discovery)
add_test(NAME containers_podman
         COMMAND ${containers_test} podman ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 43)
set_tests_properties(containers_docker containers_docker_segments containers_docker_arm6
                     containers_docker_host_network containers_docker_discovery containers_podman
                     PROPERTIES LABELS "containers" TIMEOUT 1200 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
set_tests_properties(containers_docker_segments containers_docker_arm6
                     containers_docker_host_network containers_docker_discovery
                     PROPERTIES DEPENDS containers_docker)
