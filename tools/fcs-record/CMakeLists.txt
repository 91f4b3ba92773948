add_executable(fcs-record main.cpp)
target_compile_definitions(fcs-record PRIVATE FCS_DEFAULT_SERVICES_CONFIG="${PROJECT_SOURCE_DIR}/config/services.yaml")
target_link_libraries(fcs-record PRIVATE fcs_recording fcs_manifest fcs_dds fcs_config fcs_mcap CLI11::CLI11 fcs_cli fcs_warnings)
