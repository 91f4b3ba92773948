# fcs_recording: the FCS bus as the recording tools see it (the bus table's topics, the replay plan,
# idl/fcs.idl built in as the MCAP schema text); the raw endpoints are the DDS runtime's
# (fcs/dds/raw.hpp). Used by fcs-record, fcs-replay, fcs-export, fcs-bridge.
add_library(fcs_recording STATIC src/topics.cpp src/replay.cpp)
target_include_directories(fcs_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_recording PUBLIC fcs_dds fcs_wire fcs_mcap PRIVATE fcs_warnings)
