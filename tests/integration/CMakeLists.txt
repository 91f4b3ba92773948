# Multi-process integration tests (ctest -L integration): the five services over Fast DDS, started by
# deploy/launch.sh, compared with fcs-sim. Each test uses its own DDS domain id, so they can run in
# parallel (ctest -j2), and cleans the shared-memory segments dead processes left behind.

add_executable(fcs-test-bus-probe bus_probe.cpp)
target_link_libraries(fcs-test-bus-probe PRIVATE fcs_service fcs_config CLI11::CLI11 fcs_warnings)
add_executable(fcs-test-command-probe command_probe.cpp)
target_link_libraries(fcs-test-command-probe PRIVATE fcs_service fcs_config CLI11::CLI11 fcs_warnings)
add_executable(fcs-test-health-probe health_probe.cpp)
target_link_libraries(fcs-test-health-probe PRIVATE fcs_service fcs_config CLI11::CLI11 fcs_warnings)

set(FCS_INTEGRATION_ENV
  "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# fcs_integration_test(NAME TIMEOUT_S script args...)
function(fcs_integration_test name timeout_s script)
  add_test(NAME integration.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  # RUN_SERIAL: a multi-process run gets both cores to itself (realtime bounds and stall timeouts
  # are about this run's scheduling, not a neighbour's).
  set_tests_properties(integration.${name} PROPERTIES
    RUN_SERIAL TRUE
    LABELS integration
    TIMEOUT ${timeout_s}
    ENVIRONMENT "${FCS_INTEGRATION_ENV}")
endfunction()

# The lockstep byte-identity runs (test_lockstep_matches_sim.sh SCENARIO DOMAIN [DURATION_S]): the
# paper run in full once (paper-deadzone, 20 s); the others 10 s, which takes in the reference steps
# (p at 6 s, alpha at 7 s) and the faults at 8 s with 2 s after them (detections come within 0.2 s).
#                    name                     timeout  script                            args (domain ids 71-79)
fcs_integration_test(lockstep_paper_deadzone  240      test_lockstep_matches_sim.sh      paper-deadzone 71)
fcs_integration_test(lockstep_paper_backlash  240      test_lockstep_matches_sim.sh      paper-backlash 72 10)
fcs_integration_test(realtime_paper_deadzone  180      test_realtime_tracks.sh           paper-deadzone 73)
fcs_integration_test(realtime_2khz            120      test_realtime_tracks.sh           deadzone-2khz 76 10)
fcs_integration_test(start_order_reverse      120      test_start_order.sh               reverse 74)
fcs_integration_test(start_order_random       120      test_start_order.sh               random 75)
fcs_integration_test(rogue_publisher          120      test_rogue_publisher.sh           130)
fcs_integration_test(config_cli               60       test_config_cli.sh)
fcs_integration_test(stalled_service          120      test_stalled_service.sh           stall 78)
fcs_integration_test(silent_service           120      test_stalled_service.sh           silent 79)
fcs_integration_test(bad_scenario             120      test_bad_scenario.sh              96)
# Every tool's refusals (exit 2 naming the option, the valid names, the variable); joins no bus.
fcs_integration_test(tool_errors              60       test_tool_errors.sh               95)
# What the docs claim against what the programs do (grants, topics, check-mcap.js, shard.json).
fcs_integration_test(doc_claims               60       test_doc_claims.sh)
fcs_integration_test(monitor                  120      test_monitor.sh                   97)  # and 98, 99
# Faults over DDS, domain ids 80-89: a fault scenario with reconfiguration, lockstep over five
# processes, matches fcs-sim byte for byte (health travels on surface_state to the allocator).
fcs_integration_test(lockstep_fault_stuck_reconfig    240  test_lockstep_matches_sim.sh  fault-stuck-left-elevon-wls-reconfig 80 10)
fcs_integration_test(lockstep_fault_hardover_reconfig 240  test_lockstep_matches_sim.sh  fault-hardover-pitch-flap-wls-reconfig 81 10)
fcs_integration_test(fault_cli                        120  test_fault_cli.sh  84)
# FDIR over DDS: reconfiguration from fcs-fdir's diagnosis, lockstep over six processes, equals fcs-sim;
# realtime: a fault injected with fcs-fault is detected, shown by fcs-monitor and recorded.
fcs_integration_test(lockstep_fdir_detected           240  test_lockstep_matches_sim.sh  fault-stuck-left-elevon-wls-detected 86 10)
fcs_integration_test(fdir_realtime                    120  test_fdir_realtime.sh  87)
# The limit-watches table over DDS (fdir reads aircraft_state too; a gross-residual trip isolates the
# right elevon before the residual test classifies it): lockstep equals fcs-sim.
fcs_integration_test(lockstep_fdir_watches            240  test_lockstep_matches_sim.sh  fault-float-right-elevon-watches 88 10)
# allocators/wls_fault_tolerant.yaml (W_v and u_d of the wls objective) over DDS: the right AMT
# floating, which only that preset keeps bounded (docs/FAULTS.md), the same numbers as fcs-sim.
fcs_integration_test(lockstep_fault_float_amt_fault_tolerant 240  test_lockstep_matches_sim.sh  fault-float-right-amt-wls-fault-tolerant-reconfig 82 10)
# Run-time parameters over DDS, domain ids 211-214 (docs/PARAMETERS.md): fcs-param set at a named
# lockstep step equals fcs-sim with the change in parameter_changes, byte for byte.
fcs_integration_test(param_lockstep                   240  test_param_lockstep.sh  211)
# fcs-param list on a running FDIR loop: every key the services announce, as recorded.
fcs_integration_test(param_list                       120  test_param_list.sh      212)
# Resilience and supervision, domain ids 110-119 (docs/RESILIENCE.md): one realtime run under
# launch.sh in which each service but the plant is SIGKILLed (restarted by the launcher, rejoins)
# and frozen (SIGSTOP until the bus shows it, SIGCONT), read off the bus; the plant killed in a loop
# started by hand (the others fail cleanly naming it) and under launch.sh (the run stops, blamed).
fcs_integration_test(supervision                150  test_supervision.sh  loop 110)
fcs_integration_test(kill_plant                 60   test_supervision.sh  plant 114)
# Exit 77: the realtime loop was already failing before the first signal (machine too loaded).
set_tests_properties(integration.supervision PROPERTIES SKIP_RETURN_CODE 77)
# Hot-standby controller, domain ids 120-129: SIGKILL the primary controller mid-run; the
# allocator's commands continue within a deadline and the tracking holds (docs/RESILIENCE.md).
fcs_integration_test(standby_controller               180  test_standby_controller.sh  120)
