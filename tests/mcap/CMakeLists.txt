# tests/mcap: the MCAP library (common/mcap), every test labelled `mcap` (ctest -L mcap).
#   fcs_mcap_tests       GoogleTest: round trips, truncation, SIGKILL, flipped bytes, not-MCAP files.
#   mcap_conformance_*   files written by fcs-mcap-selftest, checked with the official TypeScript
#                        reader (@mcap/core) and decoded with @foxglove/omgidl-serialization
#   mcap_reads_typescript_writer  files of the official TypeScript writer in four layouts, read
#                        back by fcs_mcap (fcs-mcap-selftest --check)
#                        (tests/mcap/js, a workspace of tests/package.json: deploy/install-deps.sh
#                        installs it; the js_installed fixture checks that it did).

add_executable(fcs-mcap-selftest selftest.cpp)
target_compile_definitions(fcs-mcap-selftest PRIVATE
  FCS_MCAP_SELFTEST_IDL="${CMAKE_CURRENT_SOURCE_DIR}/fixtures/selftest.idl")
target_link_libraries(fcs-mcap-selftest PRIVATE fcs_mcap CLI11::CLI11 fcs_warnings)

add_executable(fcs_mcap_tests test_mcap.cpp)
target_link_libraries(fcs_mcap_tests PRIVATE fcs_mcap GTest::gtest_main fcs_warnings)
gtest_discover_tests(fcs_mcap_tests PROPERTIES LABELS mcap DISCOVERY_TIMEOUT 60)

# The scripts run where they are, with the packages of tests/node_modules; FCS_MCAP_JS_DIR is where
# other suites (the recorder's) find check-mcap.js.
set(FCS_MCAP_JS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/js CACHE INTERNAL "tests/mcap/js")

if(FCS_NODE_EXECUTABLE)
  foreach(compression zstd lz4 none)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/conformance-${compression})
    add_test(NAME mcap_conformance_${compression}
      COMMAND sh -c "\"$1\" --out \"$2.mcap\" --expect \"$2.json\" --compression $3 && \"$4\" \"$5/check-mcap.js\" \"$2.mcap\" --expect \"$2.json\""
              conformance $<TARGET_FILE:fcs-mcap-selftest> ${out} ${compression} ${FCS_NODE_EXECUTABLE} ${FCS_MCAP_JS_DIR})
    set_tests_properties(mcap_conformance_${compression} PROPERTIES
      FIXTURES_REQUIRED fcs_js LABELS mcap TIMEOUT 120)
  endforeach()
  # The other direction: files from the official TypeScript writer, read by fcs_mcap.
  add_test(NAME mcap_reads_typescript_writer
    COMMAND sh -c "\"$1\" \"$2/write-mcap.js\" \"$3\" > \"$3.txt\" && while read -r file counts; do \"$4\" --check \"$file\" --expect-counts \"$counts\" || exit 1; done < \"$3.txt\""
            reverse ${FCS_NODE_EXECUTABLE} ${FCS_MCAP_JS_DIR} ${CMAKE_CURRENT_BINARY_DIR}/typescript-written $<TARGET_FILE:fcs-mcap-selftest>)
  set_tests_properties(mcap_reads_typescript_writer PROPERTIES
    FIXTURES_REQUIRED fcs_js LABELS mcap TIMEOUT 120)
else()
  message(WARNING "node not found: the MCAP conformance tests (official TypeScript reader) are not registered")
endif()
