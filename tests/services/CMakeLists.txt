# Unit tests of the service skeleton's pure parts (sample validation), no DDS traffic.
add_compile_options(${FCS_SANITIZER_TEST_OPTIONS})  # -O0 under the sanitizers (tests/CMakeLists.txt)
add_executable(fcs_services_test_validation test_validation.cpp)
target_link_libraries(fcs_services_test_validation PRIVATE fcs_dds fcs_node GTest::gtest_main fcs_warnings)
target_compile_definitions(fcs_services_test_validation PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FCS_FUZZ_SEED_DIR="${FCS_FUZZ_SEED_DIR}")
add_dependencies(fcs_services_test_validation fcs_fuzz_seeds)
gtest_discover_tests(fcs_services_test_validation PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The service skeleton's logic without DDS (peer watch, liveliness, readiness, run isolation, status,
# the standby takeover): label skeleton.
add_executable(fcs_services_test_skeleton test_skeleton.cpp)
target_include_directories(fcs_services_test_skeleton PRIVATE ${PROJECT_SOURCE_DIR}/tests/node ${PROJECT_SOURCE_DIR}/tests/unit)
target_link_libraries(fcs_services_test_skeleton PRIVATE fcs_service fcs_config GTest::gtest_main fcs_warnings)
target_compile_definitions(fcs_services_test_skeleton PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fcs_services_test_skeleton PROPERTIES LABELS skeleton DISCOVERY_TIMEOUT 60)
