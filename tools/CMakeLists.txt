add_subdirectory(fcs-sim)
add_subdirectory(fcs-plot)
# The recording tools need the DDS types and the service skeleton (idl/, services/).
if(TARGET fcs_idl AND TARGET fcs_service)
  add_subdirectory(recording)
  add_subdirectory(fcs-record)
  add_subdirectory(fcs-export)
  add_subdirectory(fcs-monitor)
endif()
