# fcs-refly: no DDS; the re-flight and its comparison are fcs_recorded's.
add_executable(fcs-refly main.cpp)
target_link_libraries(fcs-refly PRIVATE fcs_recorded fcs_config CLI11::CLI11 fcs_cli fcs_warnings)
