# fcs_recording: the FCS bus as the recording tools see it (topic table, raw CDR TopicDataType,
# idl/fcs.idl built in as the MCAP schema text). Used by fcs-record, fcs-replay and fcs-export.

# The IDL text, embedded at build time (re-generated when idl/fcs.idl changes).
file(READ ${PROJECT_SOURCE_DIR}/idl/fcs.idl FCS_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/fcs.idl)
configure_file(src/fcs_idl_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fcs_idl_text.hpp @ONLY)

add_library(fcs_recording STATIC src/topics.cpp src/raw_type.cpp src/replay.cpp)
target_include_directories(fcs_recording
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fcs_recording PUBLIC fcs_idl fcs_service fcs_mcap PRIVATE fcs_warnings)
