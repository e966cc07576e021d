# armloop across hosts: every process in its own Linux network namespace, joined by a bridge
# (tests/hosts/hosts_test.sh). Needs root (CI has it); skipped (exit 77) otherwise. Domains 80-89.
# RUN_SERIAL: they measure and assert timing, and they create network namespaces and capture.
set(hosts_test bash ${CMAKE_CURRENT_SOURCE_DIR}/hosts_test.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR})
add_test(NAME hosts_lockstep_identity_multicast
         COMMAND ${hosts_test} identity 80 multicast payload nominal)
add_test(NAME hosts_lockstep_identity_discovery_server
         COMMAND ${hosts_test} identity 81 server payload)
add_test(NAME hosts_freerun COMMAND ${hosts_test} freerun 82)
add_test(NAME hosts_link_down COMMAND ${hosts_test} link_down 83)
add_test(NAME hosts_link_down_freerun COMMAND ${hosts_test} link_down_freerun 94)
add_test(NAME hosts_rate_limit COMMAND ${hosts_test} rate_limit 84 1mbit)
set(hosts_tests hosts_lockstep_identity_multicast hosts_lockstep_identity_discovery_server
    hosts_freerun hosts_link_down hosts_link_down_freerun hosts_rate_limit)
set_tests_properties(${hosts_tests} PROPERTIES LABELS "hosts;distributed" TIMEOUT 240
                     RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# DDS Security (scripts/make-pki, the secure profile): a secured run's record, the capture, intruders.
add_test(NAME hosts_secure COMMAND ${hosts_test} secure 85)
add_test(NAME hosts_secure_intruder COMMAND ${hosts_test} intruder 86)
set_tests_properties(hosts_secure hosts_secure_intruder PROPERTIES LABELS "hosts;distributed;security"
                     TIMEOUT 240 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
