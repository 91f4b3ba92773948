# fcs_dds: the DDS runtime every FCS process joins through (services, tools, test probes, the
# ping-pong benchmark): the fastddsgen types of idl/fcs.idl (generated at build time into the build
# tree, never committed, so the type code always matches the installed Fast DDS), the conversions
# fcs-idlgen generates between them and the plain types, the participant (profiles, network
# options, run identity, DDS-Security), typed and raw readers and writers, the event queue.

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # libcrypto: the DDS-Security enclave checks (src/security.cpp)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# Generated headers are included as "fcs/idl/fcs.h", "fcs/idl/fcsPubSubTypes.h".
set(FCS_IDL_GENERATED_ROOT ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
set(FCS_IDL_GENERATED_DIR ${FCS_IDL_GENERATED_ROOT}/fcs/idl)
set(FCS_IDL_GENERATED_SOURCES
  ${FCS_IDL_GENERATED_DIR}/fcs.cxx
  ${FCS_IDL_GENERATED_DIR}/fcsPubSubTypes.cxx
  ${FCS_IDL_GENERATED_DIR}/fcsTypeObject.cxx)
set(FCS_IDL_GENERATED_HEADERS
  ${FCS_IDL_GENERATED_DIR}/fcs.h
  ${FCS_IDL_GENERATED_DIR}/fcsPubSubTypes.h
  ${FCS_IDL_GENERATED_DIR}/fcsTypeObject.h)

# -typeobject: register TypeObjects so that tools (fastdds discovery, recorders) can discover the
# types. -replace: regenerate over the previous output when the IDL changes.
add_custom_command(
  OUTPUT ${FCS_IDL_GENERATED_SOURCES} ${FCS_IDL_GENERATED_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FCS_IDL_GENERATED_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -typeobject -replace -d ${FCS_IDL_GENERATED_DIR} ${FCS_IDL_FILE}
  DEPENDS ${FCS_IDL_FILE}
  COMMENT "fastddsgen: generating FCS topic types from idl/fcs.idl"
  VERBATIM)

# Generated code is compiled without our warning flags (it is not ours to fix).
add_library(fcs_dds_types STATIC ${FCS_IDL_GENERATED_SOURCES})
target_include_directories(fcs_dds_types SYSTEM PUBLIC ${FCS_IDL_GENERATED_ROOT})
target_link_libraries(fcs_dds_types PUBLIC fastrtps fastcdr)
set_target_properties(fcs_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(fcs_dds STATIC
  ${FCS_DDS_GENERATED}/dds_types.cpp
  src/type_support.cpp
  src/bus.cpp
  src/event_queue.cpp
  src/fastdds_log.cpp
  src/participant.cpp
  src/raw.cpp
  src/security.cpp
  src/topics.cpp
)
target_include_directories(fcs_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${FCS_DDS_GENERATED})
target_link_libraries(fcs_dds
  PUBLIC fcs_dds_types fcs_bus fcs_config fastrtps spdlog::spdlog
  PRIVATE CLI11::CLI11 OpenSSL::Crypto fcs_warnings)
