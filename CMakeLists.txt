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

# Warnings on, for our own targets only.
add_library(fcs_warnings INTERFACE)
target_compile_options(fcs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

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
add_subdirectory(idl)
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
