# Unit tests of the service skeleton's pure parts (sample validation), no DDS traffic.
add_executable(fcs_services_test_validation test_validation.cpp)
target_link_libraries(fcs_services_test_validation PRIVATE fcs_dds fcs_node GTest::gtest_main fcs_warnings)
target_compile_definitions(fcs_services_test_validation PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fcs_services_test_validation PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
