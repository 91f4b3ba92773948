# fcs_campaign's tests (ctest -L campaign): one GoogleTest executable for the library, and the CLI
# end to end (threads, shards + merge, GNU parallel, fcs-sim re-flies). Test campaigns are in campaigns/
# and short (2 s runs, a few dozen of them).
add_executable(fcs_campaign_tests test_campaign.cpp test_campaign_errors.cpp test_statistics.cpp)
target_include_directories(fcs_campaign_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(fcs_campaign_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fcs_campaign_tests PRIVATE fcs_campaign fcs_config fcs_io yaml-cpp GTest::gtest_main fcs_warnings)
fcs_unity_tests(fcs_campaign_tests)
gtest_discover_tests(fcs_campaign_tests
  TEST_PREFIX campaign.
  PROPERTIES LABELS campaign
  DISCOVERY_TIMEOUT 60)

add_test(NAME campaign.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_cli.sh)
set_tests_properties(campaign.cli PROPERTIES
  LABELS campaign
  TIMEOUT 120
  ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# Campaigns as evidence (docs/CAMPAIGNS.md): summary.json's bounds and rank correlations, --until, resume after SIGKILL, rerun, kind fdir.
foreach(part summary sensitivity until resume rerun fdir)
  add_test(NAME campaign.${part} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_evidence.sh ${part})
  set_tests_properties(campaign.${part} PROPERTIES
    LABELS campaign
    TIMEOUT 120
    ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endforeach()

# deploy/slurm-campaign.sh on a one-node Slurm cluster the test starts (ctest -L slurm): the job array's
# merged shards equal a single-process campaign byte for byte.
add_test(NAME campaign.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_slurm.sh)
set_tests_properties(campaign.slurm PROPERTIES
  LABELS "campaign;slurm"
  TIMEOUT 180
  ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
