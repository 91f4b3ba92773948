add_subdirectory(fcs-sim)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fcs-plot/CMakeLists.txt)
  add_subdirectory(fcs-plot)
endif()
