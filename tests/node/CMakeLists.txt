# Node tests (ctest -L node): each service's behaviour without DDS and with a fake clock
# (common/core/include/fcs/node). One executable per node; each test_*.cpp is picked up.
file(GLOB FCS_NODE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS FCS_NODE_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  set(target fcs_node_${name})
  add_executable(${target} ${src})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/unit)
  target_compile_definitions(${target} PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE fcs_loop fcs_config GTest::gtest_main fcs_warnings)
  gtest_discover_tests(${target} PROPERTIES LABELS node DISCOVERY_TIMEOUT 60)
endforeach()
