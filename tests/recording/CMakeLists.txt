# tests/recording: fcs-record and fcs-export on a real distributed run (deploy/launch.sh, the
# lockstep paper run), checked with the official TypeScript MCAP reader (tests/mcap/js, installed by
# deploy/install-deps.sh, checked by the js_installed fixture). Labelled `mcap` and `recording`;
# serial, because a 2-core machine shared with other suites could starve the run. DDS domains 91-94
# (tests/integration uses 71-89).

if(TARGET fcs-record AND TARGET fcs-export AND TARGET fcs-replay AND FCS_NODE_EXECUTABLE)
  foreach(case paper sigkill replay)
    if(case STREQUAL paper)
      set(domain 91)
    elseif(case STREQUAL sigkill)
      set(domain 92)
    else()
      set(domain 93)  # and 94 for the replay
    endif()
    add_test(NAME recording_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_run.sh ${case} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
              ${FCS_MCAP_JS_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${case} ${domain})
    set_tests_properties(recording_${case} PROPERTIES
      FIXTURES_REQUIRED fcs_js LABELS "mcap;recording" TIMEOUT 240 RUN_SERIAL TRUE)
  endforeach()
endif()

if(TARGET fcs_recording)
  add_executable(fcs_recording_tests test_raw_type.cpp test_replay.cpp test_manifest.cpp)
  target_link_libraries(fcs_recording_tests PRIVATE fcs_recording fcs_manifest GTest::gtest_main fcs_warnings)
  fcs_unity_tests(fcs_recording_tests)
  target_compile_definitions(fcs_recording_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(fcs_recording_tests PROPERTIES LABELS "mcap;recording" DISCOVERY_TIMEOUT 60)
endif()

if(TARGET fcs_recording AND TARGET fcs_wire)
  add_executable(fcs_idl_cdr_tests test_idl_cdr.cpp)
  target_link_libraries(fcs_idl_cdr_tests PRIVATE fcs_wire fcs_recording GTest::gtest_main fcs_warnings)
  gtest_discover_tests(fcs_idl_cdr_tests PROPERTIES LABELS "mcap;recording" DISCOVERY_TIMEOUT 60)
endif()

# fcs_recorded (no DDS): a recording written in process read back as trace rows and events, rebuilt
# into a scenario; the what-if checks; where traces part.
if(TARGET fcs_recorded)
  add_executable(fcs_recorded_tests test_recorded.cpp)
  target_link_libraries(fcs_recorded_tests PRIVATE fcs_recorded fcs_manifest fcs_mcap fcs_wire fcs_config fcs_bus_table
                        GTest::gtest_main fcs_warnings)
  target_compile_definitions(fcs_recorded_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(fcs_recorded_tests PROPERTIES LABELS "unit;recording" DISCOVERY_TIMEOUT 60)
endif()

# fcs-refly of a lockstep run recorded through deploy/launch.sh --record, with a fault from
# fcs-fault and a parameter from fcs-param at named times: the re-flight is the plant's trace.csv
# and metrics.json byte for byte; with --set the flights part where the comparison says. Domain 221.
if(TARGET fcs-record AND TARGET fcs-refly AND TARGET fcs-fault AND TARGET fcs-param)
  add_test(NAME recording_refly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_refly.sh 221)
  set_tests_properties(recording_refly PROPERTIES
    LABELS "recording" TIMEOUT 180 RUN_SERIAL TRUE
    ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  # A realtime run recorded with controller.k1 set by fcs-param mid-flight: the re-flight reproduces
  # it within refly.part_*_tolerance_*, the change at its acknowledged step. Domain 222; serial, as
  # it is realtime.
  add_test(NAME recording_refly_realtime COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_refly_realtime.sh 222)
  set_tests_properties(recording_refly_realtime PROPERTIES
    LABELS "recording" TIMEOUT 120 RUN_SERIAL TRUE
    ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endif()
