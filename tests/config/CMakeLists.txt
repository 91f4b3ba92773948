# The config schema's command line (fcs-config) and its generated reference docs/CONFIG.md. No DDS:
# both run in a second or less.
add_test(NAME config.docs_current
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_docs_current.sh $<TARGET_FILE:fcs-config>
          ${PROJECT_SOURCE_DIR}/docs/CONFIG.md)
add_test(NAME config.bus_docs_current
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_docs_current.sh $<TARGET_FILE:fcs-config>
          ${PROJECT_SOURCE_DIR}/docs/BUS.md bus)
add_test(NAME config.fcs_config_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_fcs_config_cli.sh $<TARGET_FILE:fcs-config> ${PROJECT_SOURCE_DIR})
set_tests_properties(config.docs_current config.bus_docs_current config.fcs_config_cli PROPERTIES LABELS config TIMEOUT 60)
if(TARGET fcs-dictionary)
  add_test(NAME config.dictionary
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dictionary.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/fcs_dictionary.json
            $<TARGET_FILE:fcs-config>)
  set_tests_properties(config.dictionary PROPERTIES LABELS config TIMEOUT 60)
endif()
# The generated pages against their inputs (a hash, no run), and the check failing when an input
# changes (in a committed copy of the tree).
add_test(NAME config.generated_docs_current
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_docs_generated.sh ${PROJECT_SOURCE_DIR} make-results make-faults
          make-campaigns make-performance)
add_test(NAME config.generated_docs_stale_detected
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_docs_stale.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(config.generated_docs_current config.generated_docs_stale_detected PROPERTIES
  LABELS config TIMEOUT 120)
