# fcs_fault_args: the fault-command arguments of fcs-fault and fcs-bridge, checked one way.
add_library(fcs_fault_args STATIC src/fault_args.cpp)
target_include_directories(fcs_fault_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_fault_args PUBLIC fcs_core fcs_node PRIVATE fcs_warnings)
