# Google Benchmark suites. Run: build/bin/fcs-bench-core (see README "Benchmarks").
add_executable(fcs-bench-core bench_core.cpp)
target_link_libraries(fcs-bench-core PRIVATE fcs_loop fcs_config benchmark::benchmark fcs_warnings)
target_compile_definitions(fcs-bench-core PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Allocator solve times: median / worst over sweeps of v, ratio to the pseudo-inverse, wls target.
add_executable(fcs-bench-allocators bench_allocators.cpp)
target_link_libraries(fcs-bench-allocators PRIVATE fcs_loop fcs_config benchmark::benchmark fcs_warnings)
target_compile_definitions(fcs-bench-allocators PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Distributed loop vs raw Fast DDS. Benchmarks, not tests: run them by hand
# (docs/PERFORMANCE.md). fcs-bench-loop runs deploy/launch.sh and fcs-bench-pingpong from build/bin.
add_library(fcs_bench_pingpong STATIC pingpong/pingpong.cpp)
target_link_libraries(fcs_bench_pingpong PUBLIC fcs_dds fastrtps PRIVATE fcs_core fcs_warnings)
target_compile_definitions(fcs_bench_pingpong PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(fcs-bench-pingpong pingpong/main.cpp)
target_link_libraries(fcs-bench-pingpong PRIVATE fcs_bench_pingpong CLI11::CLI11 fcs_warnings)
add_executable(fcs-bench-loop loop/main.cpp)
target_link_libraries(fcs-bench-loop PRIVATE fcs_bench_pingpong fcs_config CLI11::CLI11 fcs_warnings)
target_compile_definitions(fcs-bench-loop PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Monte Carlo campaigns: runs/s against threads and the campaign's cost per run against direct
# ClosedLoop runs, ratios measured in the same run (docs/CAMPAIGNS.md). No DDS.
add_executable(fcs-bench-campaign campaign/main.cpp)
target_link_libraries(fcs-bench-campaign PRIVATE fcs_campaign fcs_config CLI11::CLI11 fcs_warnings)
target_compile_definitions(fcs-bench-campaign PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# fcs-sim's start-up, design and trace writing against the simulation alone, ratios in the same run
# (docs/PERFORMANCE.md). Spawns build/bin/fcs-sim. No DDS.
add_executable(fcs-bench-sim sim/main.cpp)
target_link_libraries(fcs-bench-sim PRIVATE fcs_loop fcs_config fcs_io CLI11::CLI11 fcs_cli fcs_warnings)
target_compile_definitions(fcs-bench-sim PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fcs-bench-sim fcs-sim)
