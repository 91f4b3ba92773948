add_executable(fcs-export main.cpp)
target_link_libraries(fcs-export PRIVATE fcs_recording fcs_service fcs_config fcs_io fcs_core fcs_mcap CLI11::CLI11 fcs_warnings)
