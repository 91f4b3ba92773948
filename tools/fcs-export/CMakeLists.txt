# fcs-export decodes with the IDL recorded in the file (common/idl): no DDS needed.

add_executable(fcs-export main.cpp)
target_link_libraries(fcs-export PRIVATE fcs_recorded fcs_wire fcs_mcap fcs_manifest fcs_config fcs_io fcs_core CLI11::CLI11
                      fcs_cli fcs_warnings)
