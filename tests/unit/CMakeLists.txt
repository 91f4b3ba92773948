# Unit tests of the core library (common/), every test labelled `unit` (ctest -L unit). Every
# test_*.cpp of this directory goes into one GoogleTest executable, fcs_unit_tests (one link instead
# of one per file; ctest still lists each test by its own name), so that suites added by others
# (e.g. test_failsafe.cpp) are picked up without editing this file.
file(GLOB FCS_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)

add_executable(fcs_unit_tests ${FCS_UNIT_TEST_SOURCES} linalg.cpp)
target_include_directories(fcs_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The tests find config/ (scenarios and presets) in the source tree.
target_compile_definitions(fcs_unit_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fcs_unit_tests PRIVATE fcs_loop fcs_config fcs_io yaml-cpp GTest::gtest_main fcs_warnings)
fcs_unity_tests(fcs_unit_tests)
# Its own translation unit (Eigen's decompositions, instantiated once), compiled beside the batches.
set_source_files_properties(linalg.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
gtest_discover_tests(fcs_unit_tests
  PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)
