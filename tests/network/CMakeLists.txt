# tests/network: deploy/netns.sh, deploy/netfault.sh and deploy/systemd (docs/DEPLOY.md), label
# `network` (ctest -L network). They need root; without it they report skipped (77). Each makes its
# own namespaces (prefix fcsn<pid>) and removes them; RESOURCE_LOCK keeps them from running side by
# side all the same, since they share /run/fcs-netns and the 10.211.0.0/16 subnets they choose from.
#   network.netns          up 3: addresses, routes, bridge; unicast and multicast between the
#                          namespaces; what is in the way refused; down and a second down; bad input
#   network.netfault       ping floods across loss in/out/both, heal, partition, heal; bad input
#   network.systemd_units  cmake --install into a temporary prefix; systemd-analyze verify of the
#                          units; fcs-service-exec's command lines; a lockstep run of the five
#                          services through it (equal to fcs-sim's); the discovery server on SIGINT
set(FCS_NETWORK_ENV
  "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  "FCS_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "CMAKE_COMMAND=${CMAKE_COMMAND}")

# fcs_network_test(NAME TIMEOUT_S script args...)
function(fcs_network_test name timeout_s script)
  add_test(NAME network.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(network.${name} PROPERTIES
    LABELS network
    TIMEOUT ${timeout_s}
    RESOURCE_LOCK fcs_netns
    SKIP_RETURN_CODE 77
    ENVIRONMENT "${FCS_NETWORK_ENV}")
endfunction()

#                name           timeout  script                    args (DDS domain ids 170-179)
fcs_network_test(netns          120      test_netns.sh)
fcs_network_test(netfault       180      test_netfault.sh)
fcs_network_test(systemd_units  300      test_systemd_units.sh     170)
# A lockstep run of the five services: both cores to itself (its step timeout is about its own
# scheduling), as tests/integration's runs.
set_tests_properties(network.systemd_units PROPERTIES RUN_SERIAL TRUE)
