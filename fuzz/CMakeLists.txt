# fuzz/: libFuzzer targets (FCS_BUILD_FUZZ=ON, clang only). The top level compiles every C/C++
# target with ASan + UBSan + fuzzer coverage when FCS_BUILD_FUZZ is on; these executables add
# libFuzzer's main. deploy/test-hardening.sh builds `fcs_fuzzers` and runs each for a bounded time
# on fuzz/corpus/<name> (committed seeds) plus the shipped config/ files.
#   fcs_fuzz_scenario     load_scenario (presets resolve in a temp copy of config/)
#   fcs_fuzz_aircraft     load_aircraft
#   fcs_fuzz_actuator     load_actuator_preset
#   fcs_fuzz_allocator    load_allocator
#   fcs_fuzz_controller   load_controller

add_custom_target(fcs_fuzzers)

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
