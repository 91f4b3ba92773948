# Node tests (ctest -L node): each service's behaviour without DDS and with a fake clock
# (common/core/include/fcs/node). Every test_*.cpp of this directory goes into one executable,
# fcs_node_tests; ctest lists each test by its own name.
file(GLOB FCS_NODE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_compile_options(${FCS_SANITIZER_TEST_OPTIONS})  # -O0 under the sanitizers (tests/CMakeLists.txt)
add_executable(fcs_node_tests ${FCS_NODE_TEST_SOURCES})
target_include_directories(fcs_node_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(fcs_node_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fcs_node_tests PRIVATE fcs_loop fcs_config GTest::gtest_main fcs_warnings)
fcs_unity_tests(fcs_node_tests)
gtest_discover_tests(fcs_node_tests PROPERTIES LABELS node DISCOVERY_TIMEOUT 60)
