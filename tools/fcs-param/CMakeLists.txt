add_executable(fcs-param main.cpp)
target_link_libraries(fcs-param PRIVATE fcs_dds fcs_config fcs_io fcs_node fcs_fault_args CLI11::CLI11 fcs_cli fcs_warnings)
target_compile_definitions(fcs-param PRIVATE FCS_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/paper-deadzone.yaml")
