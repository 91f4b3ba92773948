# fuzz/: libFuzzer targets (FCS_BUILD_FUZZ=ON, clang only). The top level compiles every C/C++
# target with ASan + UBSan + fuzzer coverage when FCS_BUILD_FUZZ is on; these executables add
# libFuzzer's main. deploy/test-hardening.sh builds `fcs_fuzzers` and runs each for a bounded time
# on fuzz/corpus/<name> (committed inputs of the config loaders), the IDL types' seeds the build makes
# from fuzz/seeds (build/fuzz-seeds/idl_<type>) and the shipped config/ files.
#   fcs_fuzz_scenario     load_scenario (presets resolve in a temp copy of config/)
#   fcs_fuzz_aircraft     load_aircraft
#   fcs_fuzz_actuator     load_actuator_preset
#   fcs_fuzz_allocator    load_allocator
#   fcs_fuzz_controller   load_controller
#   fcs_fuzz_idl_<type>   one per IDL topic type (links to fcs_fuzz_idl, which reads the type from
#                         its name): arbitrary bytes as the type's CDR payload, through
#                         <Type>PubSubType::deserialize and what the services do with the sample;
#                         only when the DDS runtime is configured (fcs_dds)

add_custom_target(fcs_fuzzers)
add_dependencies(fcs_fuzzers fcs_fuzz_seeds)

# Coverage feedback (and comparison tracing) for the code under test only, so that the unit tests
# sharing this build (deploy/test-hardening.sh) run without it.
function(fcs_fuzz_instrument lib)
  target_compile_options(${lib} PRIVATE $<$<COMPILE_LANGUAGE:C,CXX>:-fsanitize=fuzzer-no-link>)
endfunction()
fcs_fuzz_instrument(fcs_config)

function(fcs_fuzz_target name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE fcs_warnings ${ARGN})
  add_dependencies(fcs_fuzzers ${name})
endfunction()

foreach(loader scenario aircraft actuator allocator controller)
  fcs_fuzz_target(fcs_fuzz_${loader} fuzz_config_loader.cpp fcs_config)
  target_compile_definitions(fcs_fuzz_${loader} PRIVATE
    FCS_FUZZ_LOADER="${loader}" FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

if(TARGET fcs_dds)
  fcs_fuzz_instrument(fcs_dds_types)
  fcs_fuzz_instrument(fcs_dds)
  fcs_fuzz_instrument(fcs_bus)
  fcs_fuzz_instrument(fcs_node)
  # One executable; each type's target is a link to it, named fcs_fuzz_idl_<type>.
  fcs_fuzz_target(fcs_fuzz_idl fuzz_idl_sample.cpp fcs_dds fcs_node fcs_config)
  target_compile_definitions(fcs_fuzz_idl PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(type aircraft_state reference virtual_command surface_command surface_state fault_command
               surface_health service_status surface_diagnosis event)
    add_custom_command(TARGET fcs_fuzz_idl POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E create_symlink fcs_fuzz_idl $<TARGET_FILE_DIR:fcs_fuzz_idl>/fcs_fuzz_idl_${type}
      VERBATIM)
  endforeach()
endif()
