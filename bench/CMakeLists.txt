# Google Benchmark suites. Run: build/bin/fcs-bench-core (see README "Benchmarks").
add_executable(fcs-bench-core bench_core.cpp)
target_link_libraries(fcs-bench-core PRIVATE fcs_core fcs_config benchmark::benchmark fcs_warnings)
target_compile_definitions(fcs-bench-core PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Allocator solve times (issue 4): median / worst over sweeps of v, ratio to the pseudo-inverse, wls target.
add_executable(fcs-bench-allocators bench_allocators.cpp)
target_link_libraries(fcs-bench-allocators PRIVATE fcs_core fcs_config benchmark::benchmark fcs_warnings)
target_compile_definitions(fcs-bench-allocators PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
