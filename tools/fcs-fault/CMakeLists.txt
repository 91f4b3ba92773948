add_executable(fcs-fault main.cpp)
target_link_libraries(fcs-fault PRIVATE fcs_dds fcs_config fcs_core fcs_fault_args CLI11::CLI11 fcs_cli fcs_warnings)
target_compile_definitions(fcs-fault PRIVATE FCS_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/paper-deadzone.yaml")
