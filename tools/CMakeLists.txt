add_subdirectory(fcs-sim)
add_subdirectory(fcs-config)
add_subdirectory(fcs-campaign)
add_subdirectory(fcs-plot)
add_subdirectory(fcs-refly)
# The DDS tools need the DDS runtime (common/dds).
if(TARGET fcs_dds AND TARGET fcs_service)
  add_subdirectory(fcs-record)
  add_subdirectory(fcs-replay)
  add_subdirectory(fcs-export)
  add_subdirectory(fcs-dictionary)
  add_subdirectory(fcs-fault)
  add_subdirectory(fcs-param)
  add_subdirectory(fcs-monitor)
  add_subdirectory(fcs-bridge)
endif()

# The tools' mains are glue (CMakeLists.txt: fcs_glue); the libraries they call keep -O3.
foreach(tool fcs-sim fcs-config fcs-campaign fcs-refly fcs-record fcs-replay fcs-export fcs-dictionary fcs-fault
             fcs-param fcs-monitor fcs-bridge)
  if(TARGET ${tool})
    target_link_libraries(${tool} PRIVATE fcs_glue)
  endif()
endforeach()
