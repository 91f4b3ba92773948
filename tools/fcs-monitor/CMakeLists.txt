add_executable(fcs-monitor main.cpp)
target_compile_definitions(fcs-monitor PRIVATE FCS_DEFAULT_SERVICES_CONFIG="${PROJECT_SOURCE_DIR}/config/services.yaml")
target_link_libraries(fcs-monitor PRIVATE fcs_dds fcs_config fcs_io CLI11::CLI11 fcs_cli fcs_warnings)
