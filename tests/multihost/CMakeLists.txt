# Multi-host tests (ctest -L multihost): the services on network namespaces that each test builds
# with deploy/netns.sh and removes (root), network faults with nftables (deploy/netfault.sh), and
# two loops on one domain. Domain ids 150-159.
set(FCS_MULTIHOST_ENV
  "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# fcs_multihost_test(NAME TIMEOUT_S script args...)
function(fcs_multihost_test name timeout_s script)
  add_test(NAME multihost.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  # RUN_SERIAL: a multi-process run gets both cores (as the integration tests).
  set_tests_properties(multihost.${name} PROPERTIES
    RUN_SERIAL TRUE
    LABELS multihost
    TIMEOUT ${timeout_s}
    ENVIRONMENT "${FCS_MULTIHOST_ENV}")
endfunction()

#                  name                       timeout script                          args
fcs_multihost_test(lockstep_peers             240  test_lockstep_hosts.sh         peers paper-deadzone full 150)
fcs_multihost_test(lockstep_discovery_server  180  test_lockstep_hosts.sh         server paper-deadzone 5 151)
fcs_multihost_test(lockstep_loss              240  test_lockstep_hosts.sh         peers paper-deadzone 2 152 5)
fcs_multihost_test(realtime_partition         120  test_realtime_partition.sh     153 1)
fcs_multihost_test(discovery_server_killed    180  test_discovery_server_killed.sh 154)
fcs_multihost_test(host_never_up              120  test_host_never_up.sh          155)
fcs_multihost_test(by_hand                    120  test_by_hand.sh                156)
fcs_multihost_test(network_options            120  test_network_options.sh        157)
fcs_multihost_test(second_loop                120  test_second_loop.sh            158)
fcs_multihost_test(bare_discovery_server      120  test_bare_discovery_server.sh  159)
