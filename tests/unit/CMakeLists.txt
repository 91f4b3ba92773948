# Unit tests of the core library (common/): one GoogleTest executable per area, every test
# labelled `unit` (ctest -L unit). Each test_*.cpp in this directory becomes its own executable,
# so suites added by others (e.g. test_failsafe.cpp) are picked up without editing this file.
file(GLOB FCS_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)

foreach(src IN LISTS FCS_UNIT_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  set(target fcs_unit_${name})
  add_executable(${target} ${src})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # The tests find config/ (scenarios and presets) in the source tree.
  target_compile_definitions(${target} PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE fcs_loop fcs_config fcs_io yaml-cpp GTest::gtest_main fcs_warnings)
  gtest_discover_tests(${target}
    PROPERTIES LABELS unit
    DISCOVERY_TIMEOUT 60)
endforeach()
