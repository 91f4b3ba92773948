# tests/bridge: fcs-bridge, every test labelled `bridge` (ctest -L bridge). DDS domains 160-169.
#   fcs_bridge_tests         GoogleTest, no network: queues, frames, channels, subscriptions, late
#                            joiners, slow clients, sim time, JSON fault commands, config, static files
#   bridge.foxglove_lockstep the official client (@foxglove/ws-protocol) on each subprotocol during a
#                            lockstep run, decoded with @foxglove/omgidl-serialization against
#                            trace.csv step for step; a stalled client does not slow the loop
#   bridge.stalled_realtime  realtime loop latency with and without a stalled client
#   bridge.fault_commands    client-published faults: applied with --allow-fault-commands, refused
#                            without it or when bad, with the reason
#   bridge.dashboard_browser the page in Debian's chromium (puppeteer-core) during a lockstep run:
#                            every plot gets data, pause holds the plots, a fault button works, a
#                            screenshot kept in the test's directory
#   bridge.replay            fcs-replay of a recording through the bridge
#   bridge.line_path         the dashboard's plot line: breaks where samples are missing, nowhere else
#   bridge.cli               bad arguments and files (exit 2, named), a port in use (exit 1), the
#                            page over plain HTTP, 404s, a handshake without our subprotocols (400)
#   bridge.runs              an FDIR run then a plain one: a late client gets the second run's services
#                            only; five realtime runs with two clients: the final statuses, or the reason
# The node project (tests/bridge/js) is a workspace of tests/package.json, installed by
# deploy/install-deps.sh (the js_installed fixture checks that it is), as tests/mcap's.
if(NOT TARGET fcs_bridge)
  return()
endif()

add_executable(fcs_bridge_tests test_bridge.cpp)
target_compile_definitions(fcs_bridge_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fcs_bridge_tests PRIVATE fcs_bridge fcs_dds fcs_config GTest::gtest_main fcs_warnings)
gtest_discover_tests(fcs_bridge_tests PROPERTIES LABELS bridge DISCOVERY_TIMEOUT 60)

find_program(FCS_CHROMIUM_EXECUTABLE chromium PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FCS_NODE_EXECUTABLE OR NOT TARGET fcs-bridge)
  message(WARNING "node or fcs-bridge missing: the bridge's end-to-end tests are not registered")
  return()
endif()

# The dashboard's plot line decimation, in node without a browser or packages.
add_test(NAME bridge.line_path COMMAND ${FCS_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/js/line-path-test.mjs)
set_tests_properties(bridge.line_path PROPERTIES LABELS bridge ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

set(FCS_BRIDGE_JS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/js)

set(FCS_BRIDGE_ENV
  "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  "FCS_BRIDGE_JS_DIR=${FCS_BRIDGE_JS_DIR}"
  "FCS_NODE=${FCS_NODE_EXECUTABLE}"
  "FCS_CHROMIUM=${FCS_CHROMIUM_EXECUTABLE}")

# fcs_bridge_test(NAME TIMEOUT_S SERIAL script args...): output kept in the build tree
# (tests/bridge/NAME). SERIAL TRUE: the test runs alone, as it times the loop with and without
# clients (realtime latency) or needs the machine's every cycle for a client that must keep up
# (the lockstep client's completeness, the browser); FALSE: it may share the machine.
function(fcs_bridge_test name timeout_s serial script)
  add_test(NAME bridge.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(bridge.${name} PROPERTIES
    FIXTURES_REQUIRED fcs_js RUN_SERIAL ${serial} LABELS bridge TIMEOUT ${timeout_s}
    ENVIRONMENT "${FCS_BRIDGE_ENV}")
endfunction()

#               name               timeout  serial  script                       args (domain ids 160-169; replay takes 163 and 164)
fcs_bridge_test(foxglove_lockstep  150      TRUE    test_foxglove_lockstep.sh    160)
fcs_bridge_test(stalled_realtime   150      TRUE    test_stalled_realtime.sh     161)
fcs_bridge_test(fault_commands     150      FALSE   test_fault_commands.sh       162)
fcs_bridge_test(replay             150      FALSE   test_replay.sh               163)
fcs_bridge_test(cli                60       FALSE   test_cli.sh                  166)
fcs_bridge_test(runs               180      FALSE   test_runs.sh                 167)
if(FCS_CHROMIUM_EXECUTABLE)
  fcs_bridge_test(dashboard_browser 150     TRUE    test_dashboard_browser.sh    165)
else()
  message(WARNING "/usr/bin/chromium not found (Debian package chromium): bridge.dashboard_browser is not registered")
endif()
