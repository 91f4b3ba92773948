# fcs_recorded: a recording read back as a flight, without DDS (the IDL recorded in the file decodes
# it): the loop trace paired by step (fcs-export).
add_library(fcs_recorded STATIC src/trace.cpp)
target_include_directories(fcs_recorded PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_recorded PUBLIC fcs_wire fcs_core PRIVATE fcs_warnings)
