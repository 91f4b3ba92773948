# idl/: the FCS topic types. fastddsgen runs at build time into the build tree; nothing generated
# is committed, so the type code always matches the installed Fast DDS.

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(FCS_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/fcs.idl)
# Generated headers are included as "fcs/idl/fcs.h", "fcs/idl/fcsPubSubTypes.h".
set(FCS_IDL_GENERATED_ROOT ${CMAKE_CURRENT_BINARY_DIR}/generated)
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

# How every FCS process registers a topic type (fcs/idl/type_support.hpp); linked with the types, so
# that whatever uses them has it.
add_library(fcs_type_support STATIC type_support.cpp)
target_include_directories(fcs_type_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_type_support PUBLIC fastrtps PRIVATE fcs_warnings)
set_target_properties(fcs_type_support PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Generated code is compiled without our warning flags (it is not ours to fix).
add_library(fcs_idl STATIC ${FCS_IDL_GENERATED_SOURCES})
target_include_directories(fcs_idl SYSTEM PUBLIC ${FCS_IDL_GENERATED_ROOT})
target_link_libraries(fcs_idl PUBLIC fcs_type_support fastrtps fastcdr)
set_target_properties(fcs_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
