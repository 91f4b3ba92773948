# Google Benchmark suites. Run: build/bin/fcs-bench-core (see README "Benchmarks").
add_executable(fcs-bench-core bench_core.cpp)
target_link_libraries(fcs-bench-core PRIVATE fcs_core fcs_config benchmark::benchmark fcs_warnings)
target_compile_definitions(fcs-bench-core PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
