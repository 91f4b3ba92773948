# fcs_recorded: a recording read back as a flight, without DDS (the IDL recorded in the file decodes
# it): the loop trace paired by step (fcs-export, fcs-refly), the fault commands and parameter
# changes at the steps they took effect as scenario entries, and fcs-refly's re-flight and comparison.
add_library(fcs_recorded STATIC src/trace.cpp src/recording.cpp src/refly.cpp)
target_include_directories(fcs_recorded PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_recorded
  PUBLIC fcs_wire fcs_loop fcs_config fcs_core
  PRIVATE fcs_manifest fcs_mcap fcs_io fcs_node yaml-cpp fmt::fmt fcs_warnings)
# The overlay plots: tools/fcs-plot of this source tree unless FCS_PLOT names another.
target_compile_definitions(fcs_recorded PRIVATE FCS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/fcs-plot/fcs-plot")
