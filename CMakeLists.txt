cmake_minimum_required(VERSION 3.22)
project(fcs VERSION 0.1.0 LANGUAGES C CXX Fortran)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FCS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FCS_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(FCS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (deploy/test-hardening.sh)" OFF)
option(FCS_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies FCS_SANITIZE)" OFF)
option(FCS_WERROR "Warnings are errors in our own targets (deploy/test.sh; off by default: other compilers warn differently)" OFF)

# Sanitizers: for every C/C++ target of this project (not Fortran, not the system libraries). A
# report aborts the process, so a test or fuzz run that hits one fails. fuzz/ adds libFuzzer's
# coverage instrumentation to the libraries it fuzzes only. UBSan's vptr check (the dynamic type
# behind every member call and cast through a polymorphic class) is left out: it cost a fifth of
# the sanitizer build's compile time, and the dangling objects it would catch are ASan's.
if(FCS_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FCS_BUILD_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
if(FCS_SANITIZE OR FCS_BUILD_FUZZ)
  set(FCS_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
      -fno-sanitize-recover=all)
  foreach(flag IN LISTS FCS_SANITIZER_FLAGS)
    add_compile_options($<$<COMPILE_LANGUAGE:C,CXX>:${flag}>)
  endforeach()
  add_link_options($<$<LINK_LANGUAGE:C,CXX>:-fsanitize=address,undefined>)
endif()

# Warnings on, for our own targets only.
add_library(fcs_warnings INTERFACE)
target_compile_options(fcs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(FCS_WERROR)
  target_compile_options(fcs_warnings INTERFACE -Werror)
endif()

# Glue: a tool's or test probe's own sources, which read arguments and call the libraries (those stay
# at the build type's -O3). -O1 halves their compile, mostly CLI11, which is header-only and emits
# its whole parser in every tool; nothing they do is measured (bench/ keeps -O3).
add_library(fcs_glue INTERFACE)
target_compile_options(fcs_glue INTERFACE $<$<CONFIG:Release>:-O1>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)

# SLICOT (Fortran, needs LAPACK/BLAS) for the Riccati equation (SB02MD).
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)
find_package(LAPACK REQUIRED)
add_library(fcs_slicot INTERFACE)
target_link_libraries(fcs_slicot INTERFACE ${SLICOT_LIBRARY} ${LAPACK_LIBRARIES})

# Before any add_subdirectory: add_test() in a directory added earlier would be dropped.
if(FCS_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)

if(FCS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FCS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(FCS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install (docs/DEPLOY.md): `cmake --install build --prefix /opt/fcs` puts the services and tools in
# bin/, the config tree in share/fcs/config, the dashboard page in share/fcs/web/dashboard, the
# systemd units, example environment and realtime drop-in in share/fcs/systemd, their wrapper and
# the discovery server's (deploy/discovery-server.sh) in libexec/fcs, DEPLOY.md and SECURITY.md in share/doc/fcs.
# Components: runtime, config, systemd, doc.
set(FCS_INSTALL_PROGRAMS
  fcs-plant fcs-guidance fcs-controller fcs-allocator fcs-actuator-bank fcs-fdir
  fcs-sim fcs-config fcs-campaign fcs-fault fcs-monitor fcs-record fcs-replay fcs-export fcs-bridge)
foreach(program IN LISTS FCS_INSTALL_PROGRAMS)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION bin COMPONENT runtime)
  endif()
endforeach()
install(DIRECTORY config/ DESTINATION share/fcs/config COMPONENT config)
install(DIRECTORY web/dashboard/ DESTINATION share/fcs/web/dashboard COMPONENT config)
install(FILES docs/DEPLOY.md docs/SECURITY.md DESTINATION share/doc/fcs COMPONENT doc)
install(PROGRAMS deploy/systemd/fcs-service-exec deploy/discovery-server.sh DESTINATION libexec/fcs COMPONENT systemd)
install(FILES deploy/systemd/realtime.conf DESTINATION share/fcs/systemd COMPONENT systemd)
# The units and the example environment name /opt/fcs; they are installed with the prefix of this
# install (known only at install time: `cmake --install --prefix` may change it) written in.
install(CODE "set(fcs_systemd_source \"${PROJECT_SOURCE_DIR}/deploy/systemd\")
set(fcs_systemd_staging \"${PROJECT_BINARY_DIR}/deploy/systemd\")" COMPONENT systemd)
install(CODE [[
  foreach(f fcs@.service fcs-discovery-server.service fcs.target fcs.env)
    file(READ "${fcs_systemd_source}/${f}" text)
    string(REPLACE "/opt/fcs/" "${CMAKE_INSTALL_PREFIX}/" text "${text}")
    file(WRITE "${fcs_systemd_staging}/${f}" "${text}")
    file(INSTALL "${fcs_systemd_staging}/${f}" DESTINATION "${CMAKE_INSTALL_PREFIX}/share/fcs/systemd")
  endforeach()
]] COMPONENT systemd)
