# Every test runs through ctest. Unit tests mirror common/; integration tests start processes.
include(GoogleTest)

# The tests' own sources are glue (CMakeLists.txt: fcs_glue): they set cases up and check results,
# while the code under test is the libraries', at the build type's -O3. -O1 saves a third of
# their compile. On x86-64 floating point is the same at either level (no fast-math; the baseline
# instruction set has no FMA to contract into).
link_libraries(fcs_glue)

# fcs_unity_tests(TARGET): compile a multi-file test executable in batches of a few files (CMake's
# unity build), so that GoogleTest's and Eigen's templates are instantiated and optimised once per
# batch rather than once per file: about half the compile time of these targets, in the Release and
# the sanitizer builds. Each file's anonymous namespace is then shared with its batch: names there
# must be unique within the directory (tests/unit/test_support.hpp holds the shared ones).
function(fcs_unity_tests target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
endfunction()

# The JavaScript of tests/mcap/js and tests/bridge/js is one npm workspace (tests/package.json),
# installed into tests/node_modules by deploy/install-deps.sh, not by a test: the fixture fcs_js
# only checks that it is installed from the committed lockfile, and names the command if not.
find_program(FCS_NODE_EXECUTABLE node)
if(FCS_NODE_EXECUTABLE)
  add_test(NAME js_installed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/js_workspace.sh check)
  set_tests_properties(js_installed PROPERTIES FIXTURES_SETUP fcs_js LABELS "mcap;recording;bridge" TIMEOUT 30)
endif()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(config)
add_subdirectory(mcap)
add_subdirectory(recording)
# Under the sanitizers (deploy/test-hardening.sh) the node and skeleton tests compile at -O0: clang's
# instrumented -O1 of a test source costs about 2.5 times its -O0, and what those tests run is the
# libraries' code, which keeps the sanitizer build's -O1. The unit tests keep -O1: some compute their
# references in the test itself (the allocators' brute-force optimum), 3-5 times slower at -O0.
if(FCS_SANITIZE OR FCS_BUILD_FUZZ)
  set(FCS_SANITIZER_TEST_OPTIONS -O0)
endif()
add_subdirectory(services)
add_subdirectory(node)
add_subdirectory(layers)
add_subdirectory(idlgen)
add_subdirectory(interop)
add_subdirectory(campaign)
add_subdirectory(bridge)
add_subdirectory(security)
add_subdirectory(network)
add_subdirectory(multihost)

# fcs_fast_tests: the executables of the tests labelled unit, node and skeleton (these directories),
# all that deploy/test-hardening.sh builds of tests/ under the sanitizers. A directory with tests of
# those labels joins this list.
add_custom_target(fcs_fast_tests)
foreach(dir unit node services)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")
      add_dependencies(fcs_fast_tests ${target})
    endif()
  endforeach()
endforeach()
