#!/usr/bin/env bash
# Hardening checks, run by deploy/test.sh after the main ctest run (needs deploy/install-deps.sh):
#   1. the unit, node and skeleton tests (ctest -L 'unit|node|skeleton', but the sweeps over every
#      surface and fault) built with AddressSanitizer + UndefinedBehaviorSanitizer; any report aborts
#      the test, so the run fails;
#   2. every libFuzzer target of fuzz/ for a bounded time, from its seeds (fuzz/corpus/<target>
#      committed, build/fuzz-seeds/<target> made from fuzz/seeds) and, for the config loaders, the
#      shipped config/ files; any crash,
#      sanitizer report, leak, timeout or escaped exception fails, and the input that did it is
#      kept in the build dir (reproduce: <build>/bin/<target> <input>).
# One clang build (-DFCS_BUILD_FUZZ=ON, which implies the sanitizers) serves both, so common/ is
# compiled once; it builds only the targets fcs_fast_tests (tests/CMakeLists.txt: the executables of
# those tests) and fcs_fuzzers, with what they link (for the IDL targets the generated types and the
# service skeleton; no service executables, tools or benchmarks). Through ccache when it is installed
# (deploy/cmake-args.sh), so a second run compiles only what changed.
#
# Usage: deploy/test-hardening.sh [--no-unit] [--no-fuzz]
# Environment: FCS_HARDENING_BUILD_DIR (default build-hardening); FCS_FUZZ_SECONDS per config
# loader target (default 12) and FCS_FUZZ_IDL_SECONDS per IDL type (default 3: fixed-size CDR
# samples, whose coverage levels off within seconds); FCS_JOBS (default 2: build jobs, and
# fuzzers run side by side).
set -euo pipefail
cd "$(dirname "$0")/.."
source deploy/cmake-args.sh

run_unit=1
run_fuzz=1
for arg in "$@"; do
  case "$arg" in
    --no-unit) run_unit=0 ;;
    --no-fuzz) run_fuzz=0 ;;
    *) echo "usage: $0 [--no-unit] [--no-fuzz]" >&2; exit 2 ;;
  esac
done

build_dir=${FCS_HARDENING_BUILD_DIR:-build-hardening}
fuzz_seconds=${FCS_FUZZ_SECONDS:-12}
fuzz_idl_seconds=${FCS_FUZZ_IDL_SECONDS:-3}
jobs=${FCS_JOBS:-2}
# For deploy/test.sh's table of where the time went.
report() { if [ -n "${FCS_STAGE_TIMES:-}" ]; then printf 'hardening\t%s\n' "$1" >>"$FCS_STAGE_TIMES"; fi; }

# -O1 -g1: the sanitizers' recommended optimisation, with line numbers in reports; no -DNDEBUG,
# so assertions (ours and Eigen's index checks) are on too.
start=$SECONDS
fcs_cmake_args "$build_dir"
CC=clang CXX=clang++ cmake -S . -B "$build_dir" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DFCS_BUILD_FUZZ=ON -DFCS_BUILD_TESTS=ON -DFCS_BUILD_BENCH=OFF "${FCS_CMAKE_ARGS[@]}" >/dev/null

targets=()
if [ "$run_unit" = 1 ]; then targets+=(fcs_fast_tests); fi
if [ "$run_fuzz" = 1 ]; then targets+=(fcs_fuzzers); fi
[ ${#targets[@]} -gt 0 ] || exit 0
echo "test-hardening: building ${targets[*]} with ASan + UBSan in $build_dir"
(
  fcs_ccache_log "$build_dir/ccache-stats.log"
  cmake --build "$build_dir" -j"$jobs" --target "${targets[@]}"
)
read -r -a cached < <(fcs_ccache_counts "$build_dir/ccache-stats.log")
report "build $((SECONDS - start)) s (ccache: ${cached[0]} hits, ${cached[1]} compiled)"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# The sweeps over every surface and fault run 15-20x slower under the sanitizers (a minute each) and
# add no code path: the single-fault runs and the fault model tests take the same ones. The Release
# ctest of deploy/test.sh runs them.
readonly sweeps='^(FaultRuns\.PaperDeadzoneWithAFaultAtEightSeconds|FdirRuns\.EveryFaultOnEverySurfaceIsDetectedOnThatSurface|FaultRunsFaultTolerantWls\.(EverySurfaceAndFaultStaysBounded|ReconfigurationLowersTheClosedLoopAllocationErrorForEveryStuckAndHardover))$'
if [ "$run_unit" = 1 ]; then
  start=$SECONDS
  echo "test-hardening: unit, node and skeleton tests under ASan + UBSan (without the fault sweeps)"
  ctest --test-dir "$build_dir" -L '^(unit|node|skeleton)$' -E "$sweeps" -j"$jobs" --output-on-failure
  report "sanitizer tests $((SECONDS - start)) s"
fi

[ "$run_fuzz" = 1 ] || exit 0

# Fuzz target -> the config/ directory whose files are extra seeds ("" for none).
declare -A seeds=(
  [fcs_fuzz_scenario]=config/scenarios
  [fcs_fuzz_aircraft]=config/aircraft
  [fcs_fuzz_actuator]=config/actuators
  [fcs_fuzz_allocator]=config/allocators
  [fcs_fuzz_controller]=config/controllers
)
fuzzers=()
for f in "$build_dir"/bin/fcs_fuzz_*; do
  # fcs_fuzz_idl itself only serves its fcs_fuzz_idl_<type> links.
  [ -x "$f" ] && [ "$(basename "$f")" != fcs_fuzz_idl ] && fuzzers+=("$(basename "$f")")
done
if [ ${#fuzzers[@]} -eq 0 ]; then echo "test-hardening: no fuzz targets built" >&2; exit 1; fi

out_dir="$build_dir/fuzz-out"
mkdir -p "$out_dir"
run_fuzzer() {
  local name=$1 short=${1#fcs_fuzz_}
  local corpus="$out_dir/corpus/$short" artifacts="$out_dir/artifacts/$short"
  mkdir -p "$corpus" "$artifacts"
  local seconds=$fuzz_seconds
  [[ "$name" == fcs_fuzz_idl_* ]] && seconds=$fuzz_idl_seconds
  local args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
              -artifact_prefix="$artifacts/")
  [ -f "fuzz/$short.dict" ] && args+=(-dict="fuzz/$short.dict")
  [[ "$name" == fcs_fuzz_idl_* ]] && [ -f fuzz/idl.dict ] && args+=(-dict=fuzz/idl.dict)
  [ -n "${seeds[$name]:-}" ] && [ -f fuzz/config.dict ] && args+=(-dict=fuzz/config.dict)
  local dirs=("$corpus")
  [ -d "fuzz/corpus/$short" ] && dirs+=("fuzz/corpus/$short")
  [ -d "$build_dir/fuzz-seeds/$short" ] && dirs+=("$build_dir/fuzz-seeds/$short")
  [ -n "${seeds[$name]:-}" ] && dirs+=("${seeds[$name]}")
  "$build_dir/bin/$name" "${args[@]}" "${dirs[@]}" >"$out_dir/$short.log" 2>&1
}

# Targets failing because of a bug outside fuzz/ that is known and reported (target -> the bug).
# They still run and their report is shown, but they do not fail this script; the day one
# passes, it says so and its line here should go.
declare -A known_failures=()

start=$SECONDS
echo "test-hardening: fuzzing ${#fuzzers[@]} targets (config loaders ${fuzz_seconds} s, IDL types ${fuzz_idl_seconds} s each), $jobs at a time"
declare -A pid_of=()
failed=()
finish_one() {
  local pid name
  wait -n -p pid "${!pid_of[@]}" && rc=0 || rc=$?
  name=${pid_of[$pid]}
  unset "pid_of[$pid]"
  local log="$out_dir/${name#fcs_fuzz_}.log"
  local known=${known_failures[$name]:-}
  if [ "$rc" -eq 0 ] && [ -n "$known" ]; then
    echo "  $name: passes now -- remove it from known_failures in $0 (was: $known)"
  elif [ "$rc" -eq 0 ]; then
    echo "  $name: ok ($(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$') runs," \
         "corpus $(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -1))"
  else
    if [ -n "$known" ]; then
      echo "  $name: KNOWN FAILURE (exit $rc), not counted: $known"
    else
      echo "  $name: FAILED (exit $rc); log $log, inputs in $out_dir/artifacts/${name#fcs_fuzz_}/:"
      failed+=("$name")
    fi
    grep -E 'ERROR: |runtime error|^fuzz_[a-z_]+\(|Test unit written' "$log" | head -8 | sed 's/^/    /'
  fi
}
for name in "${fuzzers[@]}"; do
  while [ ${#pid_of[@]} -ge "$jobs" ]; do finish_one; done
  run_fuzzer "$name" &
  pid_of[$!]=$name
done
while [ ${#pid_of[@]} -gt 0 ]; do finish_one; done
report "fuzzing $((SECONDS - start)) s"

if [ ${#failed[@]} -gt 0 ]; then
  echo "test-hardening: fuzzing found ${#failed[@]} failing target(s): ${failed[*]}" >&2
  exit 1
fi
echo "test-hardening: ok"
