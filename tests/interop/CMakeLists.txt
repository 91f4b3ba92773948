# tests/interop: another vendor's DDS on the FCS bus (docs/INTEROP.md). Cyclone DDS C programs whose
# types Cyclone's own idlc generates at build time from idl/fcs.idl -- the one IDL, accepted as it
# is (bounded strings, enums and @key included), nothing copied or respelled -- run against
# lockstep runs of the five Fast DDS services. Label `interop`; DDS domains 140-149.

option(FCS_BUILD_INTEROP "Build the Cyclone DDS interoperability tests (Debian cyclonedds-dev, cyclonedds-tools)" ON)
if(NOT FCS_BUILD_INTEROP)
  return()
endif()
find_package(CycloneDDS REQUIRED)

# Final extensibility stated, not left to idlc's default (which it announces may become appendable):
# Fast DDS 2.9 writes and reads every FCS type as plain CDR (XCDR1) of a final type.
idlc_generate(TARGET fcs_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/fcs.idl DEFAULT_EXTENSIBILITY final)

# The generated fcs.c once, in this library (PRIVATE: its sources would be compiled into each program
# again); its fcs.h through the include directory.
add_library(fcs_cyclone_bus STATIC cyclone_bus.c)
target_link_libraries(fcs_cyclone_bus PRIVATE fcs_cyclone_types PUBLIC CycloneDDS::ddsc)
target_include_directories(fcs_cyclone_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
# fcs_warnings is C++ (-Wnon-virtual-dtor); the C programs get the C subset. idlc's fcs.c is compiled
# here too: it is not ours, so its warnings stay off.
set(FCS_INTEROP_C_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
set_source_files_properties(cyclone_bus.c cyclone_observer.c cyclone_fault.c cyclone_param.c PROPERTIES
  COMPILE_OPTIONS "${FCS_INTEROP_C_WARNINGS}")
foreach(program observer fault param)
  add_executable(fcs-cyclone-${program} cyclone_${program}.c)
  target_link_libraries(fcs-cyclone-${program} PRIVATE fcs_cyclone_bus)
endforeach()
set_target_properties(fcs_cyclone_bus fcs-cyclone-observer fcs-cyclone-fault fcs-cyclone-param PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON)

# fcs_interop_test(NAME TIMEOUT_S script args...): as tests/integration's, serial (a multi-process run
# gets both cores), with the Cyclone programs' binaries beside the services'.
function(fcs_interop_test name timeout_s script)
  add_test(NAME interop.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(interop.${name} PROPERTIES
    RUN_SERIAL TRUE
    LABELS interop
    TIMEOUT ${timeout_s}
    ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endfunction()

#                name                    timeout  script                     args (domain ids 140-149)
fcs_interop_test(cyclone_reader          120      test_cyclone_reader.sh     paper-none 140)
fcs_interop_test(cyclone_fault_writer    120      test_cyclone_fault.sh      142)
fcs_interop_test(cyclone_joins_run       240      test_cyclone_joins_run.sh  paper-none 141)
fcs_interop_test(cyclone_param_writer    120      test_cyclone_param.sh      143)
# No process registers a topic type around fcs::idl::register_type (a source check: no DDS, no build).
add_test(NAME interop.type_registration COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_type_registration.sh)
set_tests_properties(interop.type_registration PROPERTIES LABELS interop TIMEOUT 30
  ENVIRONMENT "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
