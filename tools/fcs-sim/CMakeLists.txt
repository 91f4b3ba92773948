add_executable(fcs-sim main.cpp)
target_link_libraries(fcs-sim PRIVATE fcs_loop fcs_config fcs_io CLI11::CLI11 fcs_cli fcs_warnings)
