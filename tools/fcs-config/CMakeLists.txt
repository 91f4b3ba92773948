add_executable(fcs-config main.cpp)
target_link_libraries(fcs-config PRIVATE fcs_config fcs_campaign CLI11::CLI11 fcs_cli fcs_warnings)

# docs/CONFIG.md from the schema: `cmake --build build --target config-doc` (ctest config.docs_current
# fails while the committed file differs).
add_custom_target(config-doc
  COMMAND ${CMAKE_COMMAND} -DFCS_CONFIG=$<TARGET_FILE:fcs-config> -DOUT=${PROJECT_SOURCE_DIR}/docs/CONFIG.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_doc.cmake
  DEPENDS fcs-config
  COMMENT "Writing docs/CONFIG.md from the config schema"
  VERBATIM)
add_custom_target(bus-doc
  COMMAND ${CMAKE_COMMAND} -DFCS_CONFIG=$<TARGET_FILE:fcs-config> -DWHAT=bus -DOUT=${PROJECT_SOURCE_DIR}/docs/BUS.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_doc.cmake
  DEPENDS fcs-config
  COMMENT "Writing docs/BUS.md from the bus table"
  VERBATIM)
