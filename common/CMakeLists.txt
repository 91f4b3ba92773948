# common/: the FCS core (pure C++17 + Eigen: no DDS, no clock, no I/O), plus the config loader and
# the trace/metrics writers that the simulator and the services share.

add_library(fcs_core STATIC
  core/src/types.cpp
  core/src/model.cpp
  core/src/actuator.cpp
  core/src/allocator.cpp
  core/src/riccati.cpp
  core/src/design.cpp
  core/src/controller.cpp
  core/src/reference.cpp
  core/src/metrics.cpp
  core/src/scenario.cpp
  core/src/closed_loop.cpp
  core/src/fault.cpp
  core/src/fdir.cpp
  core/src/failsafe.cpp
  core/src/node/node.cpp
  core/src/node/bus_table.cpp
  core/src/node/loop_node.cpp
  core/src/node/guidance.cpp
  core/src/node/controller.cpp
  core/src/node/allocator.cpp
  core/src/node/actuator_bank.cpp
  core/src/node/plant.cpp
  core/src/node/fdir.cpp
  core/src/node/fields.cpp
  core/src/node/watch.cpp
)
target_include_directories(fcs_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(fcs_core PUBLIC Eigen3::Eigen PRIVATE fcs_slicot fmt::fmt fcs_warnings)

# The IDL subset parser and CDR decoder, and idl/fcs.idl built in (re-generated when it changes):
# recordings' schemas, fcs_dictionary.json, the field names config tables name.
file(READ ${PROJECT_SOURCE_DIR}/idl/fcs.idl FCS_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/fcs.idl)
configure_file(idl/src/fcs_idl_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fcs_idl_text.hpp @ONLY)
add_library(fcs_idl_cdr STATIC idl/src/idl_cdr.cpp idl/src/idl_text.cpp)
target_include_directories(fcs_idl_cdr
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/idl/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fcs_idl_cdr PRIVATE fcs_warnings)

add_library(fcs_config STATIC
  config/src/loader.cpp
  config/src/services.cpp
  config/src/schema.cpp
  config/src/tables.cpp
  config/src/validate.cpp
  config/src/markdown.cpp
  config/src/inspect.cpp
  config/src/inventory.cpp
  config/src/bridge.cpp
  config/src/tree.cpp
  config/src/idl_fields.cpp
)
target_include_directories(fcs_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/config/include)
target_link_libraries(fcs_config PUBLIC fcs_core PRIVATE fcs_idl_cdr yaml-cpp fcs_warnings)

add_library(fcs_io STATIC io/src/trace_csv.cpp io/src/metrics_json.cpp)
target_include_directories(fcs_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include)
target_link_libraries(fcs_io PUBLIC fcs_core PRIVATE fcs_warnings)

# MCAP writer/reader (fcs-record, fcs-replay, fcs-export).
add_subdirectory(mcap)

# Monte Carlo campaigns (tools/fcs-campaign).
add_subdirectory(campaign)
