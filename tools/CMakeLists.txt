add_subdirectory(fcs-sim)
add_subdirectory(fcs-plot)
