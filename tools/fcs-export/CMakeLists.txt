# fcs-export decodes with the IDL recorded in the file (idl_cdr): no DDS needed.
add_library(fcs_idl_cdr STATIC idl_cdr.cpp)
target_include_directories(fcs_idl_cdr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fcs_idl_cdr PRIVATE fcs_warnings)

add_executable(fcs-export main.cpp)
target_link_libraries(fcs-export PRIVATE fcs_idl_cdr fcs_mcap fcs_config fcs_io fcs_core CLI11::CLI11 fcs_warnings)
