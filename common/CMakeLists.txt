# common/: every library FCS is made of, one folder each, in layers (docs/ARCHITECTURE.md). A target
# links only the layers below it, and its include directory is its own, so an include that runs up
# a layer does not compile (deploy/check-layers.py says which):
#   units, core                 the mathematics (Eigen, SLICOT): no DDS, no clock, no I/O
#   wire                        the IDL parser, CDR decoder, the IDL's field facts; fcs-idlgen
#   bus                         the bus table and the per-topic layer fcs-idlgen generates from idl/fcs.idl
#   node                        each service's behaviour as a node (no DDS, no wall clock)
#   loop                        the in-process closed loop and fly(scenario)
#   config, io, mcap, campaign  YAML loaders, trace/metrics writers, MCAP, Monte Carlo campaigns
#   dds                         the DDS runtime: participant, security, typed and raw endpoints
#   service, recording, fault_args   the service skeleton, the recording library, fault arguments
#   recorded                    a recording read back as a flight (no DDS): its trace, its events as
#                               scenario entries, fcs-refly's re-flight and comparison

set(FCS_IDL_FILE ${PROJECT_SOURCE_DIR}/idl/fcs.idl)

add_library(fcs_units STATIC units/src/units.cpp)
target_include_directories(fcs_units PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/units/include)
target_link_libraries(fcs_units PRIVATE fcs_warnings)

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
  core/src/components.cpp
  core/src/events.cpp
  core/src/parameters.cpp
  core/src/fault.cpp
  core/src/fdir.cpp
  core/src/failsafe.cpp
)
target_include_directories(fcs_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(fcs_core PUBLIC Eigen3::Eigen PRIVATE fcs_slicot fmt::fmt fcs_warnings)

# The IDL subset parser, CDR decoder and field facts, and idl/fcs.idl built in (re-generated when it
# changes): recordings' schemas, fcs_dictionary.json, the field names config tables name.
file(READ ${FCS_IDL_FILE} FCS_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FCS_IDL_FILE})
configure_file(wire/src/fcs_idl_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fcs_idl_text.hpp @ONLY)
add_library(fcs_wire STATIC wire/src/idl_cdr.cpp wire/src/idl_facts.cpp wire/src/idl_text.cpp)
target_include_directories(fcs_wire
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/wire/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fcs_wire PRIVATE fcs_units fcs_warnings)

# The bus table (hand-written: topics, producers, consumers, QoS profile names) ...
add_library(fcs_bus_table STATIC bus/src/bus_table.cpp bus/src/verdict.cpp)
target_include_directories(fcs_bus_table PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bus/include)
target_link_libraries(fcs_bus_table PRIVATE fcs_warnings)

# ... and fcs-idlgen, which generates the per-topic layer from idl/fcs.idl and that table.
add_executable(fcs-idlgen wire/gen/fcs_idlgen.cpp)
target_link_libraries(fcs-idlgen PRIVATE fcs_wire fcs_bus_table fcs_warnings)
set(FCS_BUS_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/bus/generated)
set(FCS_DDS_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/dds/generated)
add_custom_command(
  OUTPUT ${FCS_BUS_GENERATED}/fcs/bus/types.hpp ${FCS_BUS_GENERATED}/bus_types.cpp
         ${FCS_DDS_GENERATED}/fcs/dds/types.hpp ${FCS_DDS_GENERATED}/dds_types.cpp
  COMMAND fcs-idlgen --idl ${FCS_IDL_FILE} --bus ${FCS_BUS_GENERATED} --dds ${FCS_DDS_GENERATED}
  DEPENDS fcs-idlgen ${FCS_IDL_FILE}
  COMMENT "fcs-idlgen: the per-topic layer from idl/fcs.idl and the bus table"
  VERBATIM)

# The fuzzers' seed samples (fuzz/seeds/*.seed, field by field) as CDR payloads of today's IDL, in
# build/fuzz-seeds/idl_<topic>/: a field added to the IDL is in them (zero) with nothing else edited.
file(GLOB FCS_FUZZ_SEED_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/seeds/*.seed)
set(FCS_FUZZ_SEED_DIR ${PROJECT_BINARY_DIR}/fuzz-seeds CACHE INTERNAL "the generated fuzz seeds")
add_custom_command(
  OUTPUT ${FCS_FUZZ_SEED_DIR}/stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${FCS_FUZZ_SEED_DIR}
  COMMAND fcs-idlgen --idl ${FCS_IDL_FILE} --seeds ${PROJECT_SOURCE_DIR}/fuzz/seeds --seeds-out ${FCS_FUZZ_SEED_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${FCS_FUZZ_SEED_DIR}/stamp
  DEPENDS fcs-idlgen ${FCS_IDL_FILE} ${FCS_FUZZ_SEED_FILES}
  COMMENT "fcs-idlgen: the fuzz seeds as payloads of idl/fcs.idl"
  VERBATIM)
add_custom_target(fcs_fuzz_seeds ALL DEPENDS ${FCS_FUZZ_SEED_DIR}/stamp)

# The plain types, field tables, value checks and topic list (no DDS).
add_library(fcs_bus STATIC ${FCS_BUS_GENERATED}/bus_types.cpp)
target_include_directories(fcs_bus PUBLIC ${FCS_BUS_GENERATED})
target_link_libraries(fcs_bus PUBLIC fcs_bus_table PRIVATE fcs_warnings)

add_library(fcs_node STATIC
  node/src/node.cpp
  node/src/loop_node.cpp
  node/src/guidance.cpp
  node/src/controller.cpp
  node/src/allocator.cpp
  node/src/actuator_bank.cpp
  node/src/plant.cpp
  node/src/fdir.cpp
  node/src/fields.cpp
  node/src/watch.cpp
  node/src/samples.cpp
  node/src/quantiles.cpp
  node/src/parameters.cpp
)
target_include_directories(fcs_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node/include)
target_link_libraries(fcs_node PUBLIC fcs_core fcs_bus PRIVATE fmt::fmt fcs_warnings)

add_library(fcs_loop STATIC loop/src/closed_loop.cpp loop/src/fly.cpp)
target_include_directories(fcs_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/loop/include)
target_link_libraries(fcs_loop PUBLIC fcs_node PRIVATE fcs_warnings)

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
  config/src/node_settings.cpp
  config/src/parameters.cpp
)
target_include_directories(fcs_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/config/include)
target_link_libraries(fcs_config PUBLIC fcs_core fcs_node fcs_units PRIVATE fcs_wire yaml-cpp fcs_warnings)

add_library(fcs_io STATIC io/src/trace_csv.cpp io/src/metrics_json.cpp io/src/json.cpp)
target_include_directories(fcs_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include)
target_link_libraries(fcs_io PUBLIC fcs_core PRIVATE fcs_warnings)

# MCAP writer/reader (fcs-record, fcs-replay, fcs-export).
add_subdirectory(mcap)

# Monte Carlo campaigns (tools/fcs-campaign).
add_subdirectory(campaign)

# The DDS runtime and what is built on it: without Fast DDS only the in-process parts are built.
add_subdirectory(cli)
add_subdirectory(dds)
add_subdirectory(service)
add_subdirectory(recording)
add_subdirectory(fault_args)
add_subdirectory(recorded)

# The libraries compile in unity batches of up to eight sources, as the multi-file test executables
# do (tests/CMakeLists.txt): the headers, Eigen's templates above all, are parsed, instantiated and
# optimised once per batch. A batch shares one anonymous namespace, so names there are unique
# within a library. GCC's -Wsubobject-linkage would flag every class of a source whose members use
# that namespace's types (a batch includes the sources as headers); it says nothing about one file.
# Not fcs_dds: Fast DDS's headers declare comparison operators that make Eigen's ambiguous.
foreach(lib fcs_core fcs_node fcs_config fcs_campaign fcs_service fcs_io fcs_mcap fcs_wire fcs_loop fcs_recording
            fcs_recorded)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    target_compile_options(${lib} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endif()
endforeach()
