# fcs_recording: the FCS bus as the recording tools see it (the bus table's topics, the replay plan,
# idl/fcs.idl built in as the MCAP schema text); the raw endpoints are the services' bus
# (services/skeleton, fcs/service/raw.hpp). Used by fcs-record, fcs-replay, fcs-export, fcs-bridge.

add_library(fcs_recording STATIC src/topics.cpp src/replay.cpp)
target_include_directories(fcs_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_recording PUBLIC fcs_idl fcs_idl_cdr fcs_service fcs_mcap PRIVATE fcs_warnings)
