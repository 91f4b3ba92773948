#!/usr/bin/env bash
# The test command. Works on a fresh Debian 12 machine as root (or with sudo).
#   deploy/test.sh [extra ctest args]
#     installs the Debian dependencies and the tests' JavaScript (deploy/install-deps.sh), builds
#     (Release, warnings as errors, through ccache when it is installed), checks the style
#     (deploy/check-style.sh: clang-format, clang-tidy on every translation unit), runs every test
#     through ctest, then the hardening checks (deploy/test-hardening.sh: the unit, node and skeleton
#     tests under ASan + UBSan, the fuzzers; FCS_HARDENING=0 skips them).
#     The sanitizer build and tests, then clang-tidy (once the Release build is done), run beside
#     the Release build and ctest at idle priority (SCHED_IDLE): they get only the cycles those
#     leave (the build's last single jobs, most of a realtime run's), so the multi-process tests keep
#     the cores they had when run alone, and the SCHED_FIFO services are never preempted by them;
#     the fuzzers, which run for a fixed time, come after ctest. FCS_BESIDE=0 runs everything one
#     after the other instead (to time each stage alone).
#   deploy/test.sh --quick [extra ctest args]
#     the same install check and incremental build, then the unit, node and skeleton tests and the
#     doc-freshness checks (ctest -L 'unit|node|skeleton|config'), clang-format, and clang-tidy on
#     the translation units changed against the upstream branch (deploy/check-style.sh --changed).
# Both end with where the time went: each stage's wall and CPU seconds (its processes' user + system
# time), how busy that kept the cores, and the 15 slowest tests.
# Environment: FCS_BUILD_DIR (default build), FCS_JOBS (default 2: build, style and ctest jobs).
set -euo pipefail
cd "$(dirname "$0")/.."
source deploy/cmake-args.sh

quick=0
if [ "${1:-}" = --quick ]; then
  quick=1
  shift
fi
build_dir=${FCS_BUILD_DIR:-build}
jobs=${FCS_JOBS:-2}
readonly quick_labels='^(unit|node|skeleton|config)$'

beside=${FCS_BESIDE:-1}
[ "${FCS_HARDENING:-1}" != 0 ] && hardening=1 || hardening=0

# Each stage's wall and CPU time, and what the scripts say of its parts (lines "stage<TAB>note" in
# FCS_STAGE_TIMES, e.g. "style<TAB>clang-tidy 213 s"), for the table at the end.
stage_names=() stage_secs=() stage_cpus=() stage_notes=()
clk_tck=$(getconf CLK_TCK)
export FCS_STAGE_TIMES
FCS_STAGE_TIMES=$(mktemp "${TMPDIR:-/tmp}/fcs-stage-times.XXXXXX")
junit=""
load_at_start=$(cut -d' ' -f1-3 /proc/loadavg)
start_all=$SECONDS

parts_of() {  # the notes reported for stage $1, joined by commas
  awk -F'\t' -v s="$1" '$1 == s { printf "%s%s", n++ ? ", " : "", $2 }' "$FCS_STAGE_TIMES"
}

# CPU seconds (user + system) of what this (sub)shell has started and waited for: its children's
# times in /proc/PID/stat (cutime, cstime), which include theirs. write_cpu FILE writes them.
write_cpu() {
  local f
  read -r -a f <"/proc/$BASHPID/stat"
  echo $(((f[15] + f[16]) / clk_tck)) >"$1"
}
cpu_file=$(mktemp "${TMPDIR:-/tmp}/fcs-stage-cpu.XXXXXX")

# stage NAME COMMAND...: runs COMMAND (in a subshell, whose CPU time is then its own), records its
# times; its failure ends the run (after the table).
stage() {
  local name=$1 start=$SECONDS rc=0 note
  shift
  echo "test.sh: == $name"
  ( rc=0; "$@" || rc=$?; write_cpu "$cpu_file"; exit "$rc" ) || rc=$?
  note=$(parts_of "$name")
  [ "$rc" -eq 0 ] || note="FAILED (exit $rc)${note:+; $note}"
  stage_names+=("$name") stage_secs+=($((SECONDS - start))) stage_cpus+=("$(cat "$cpu_file" 2>/dev/null || echo "?")")
  stage_notes+=("$note")
  return "$rc"
}

summary() {
  local rc=$? i
  trap - EXIT
  # What still runs beside ctest (its own process group) goes with us.
  if [ -n "${beside_pid:-}" ]; then kill -TERM -- "-$beside_pid" 2>/dev/null || true; fi
  echo
  echo "test.sh: where the time went ($([ "$quick" = 1 ] && echo "--quick" || echo "full"); load average" \
       "$load_at_start at the start, $(cut -d' ' -f1-3 /proc/loadavg) at the end, $(nproc) cores)"
  local cpu_total=0 wall_total=$((SECONDS - start_all))
  printf '  %-10s %7s %7s  %s\n' stage seconds "CPU s" ""
  for i in "${!stage_names[@]}"; do
    printf '  %-10s %7d %7s  %s\n' "${stage_names[$i]}" "${stage_secs[$i]}" "${stage_cpus[$i]}" "${stage_notes[$i]}"
    [[ ${stage_cpus[$i]} == "?" ]] || cpu_total=$((cpu_total + stage_cpus[i]))
  done
  # The cores' busy share: what the stages used of the wall time's CPU seconds.
  printf '  %-10s %7d %7d  %d %% of %d cores\n' total "$wall_total" "$cpu_total" \
    $((100 * cpu_total / ((wall_total > 0 ? wall_total : 1) * $(nproc)))) "$(nproc)"
  if [ -n "$junit" ] && [ -s "$junit" ]; then
    echo "  the 15 slowest tests (ctest -j$jobs; wall seconds each):"
    /usr/bin/python3 - "$junit" <<'EOF' || true
import sys
import xml.etree.ElementTree as ET
cases = ET.parse(sys.argv[1]).getroot().iter("testcase")
rows = sorted(((float(c.get("time", 0)), c.get("name"), c.get("status", "")) for c in cases), reverse=True)
for t, name, status in rows[:15]:
    print("    %7.1f  %s%s" % (t, name, "" if status in ("run", "") else "  (" + status + ")"))
EOF
  fi
  rm -f "$FCS_STAGE_TIMES" "$cpu_file"
  [ -z "${beside_dir:-}" ] || rm -rf "$beside_dir"
  exit "$rc"
}
trap summary EXIT

configure_and_build() {
  local counts
  fcs_cmake_args "$build_dir"
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DFCS_WERROR=ON "${FCS_CMAKE_ARGS[@]}" >/dev/null
  (
    fcs_ccache_log "$build_dir/ccache-stats.log"
    cmake --build "$build_dir" -j"$jobs"
  )
  read -r -a counts < <(fcs_ccache_counts "$build_dir/ccache-stats.log")
  printf 'build\tccache: %d hits, %d compiled\n' "${counts[0]}" "${counts[1]}" >>"$FCS_STAGE_TIMES"
}

run_ctest() {  # (in stage's subshell: $junit is set before it)
  # Leftovers of killed DDS runs would let old shared-memory segments leak into new tests.
  rm -rf /dev/shm/fastrtps_* /dev/shm/fast_datasharing* 2>/dev/null || true
  rm -f "$junit"
  ctest --test-dir "$build_dir" -j"$jobs" --output-on-failure --output-junit "$junit" "$@"
}

# Beside the Release build and ctest, at idle priority: the sanitizer build and tests, then
# clang-tidy once the Release build is done ($beside_dir/built); each one's output and exit status
# in $beside_dir. beside_done waits for them and shows what they said.
idle() { if command -v chrt >/dev/null 2>&1; then chrt --idle 0 "$@"; else nice -n 19 "$@"; fi; }
start_beside() {
  beside_dir=$(mktemp -d "${TMPDIR:-/tmp}/fcs-beside.XXXXXX")
  beside_start=$SECONDS
  set -m  # the job gets a process group of its own, so that everything it started can be stopped
  (
    rc=0
    if [ "$hardening" = 1 ]; then
      idle ./deploy/test-hardening.sh --no-fuzz >"$beside_dir/hardening.log" 2>&1 || rc=$?
      echo "$rc" >"$beside_dir/hardening.rc"
    fi
    while [ ! -e "$beside_dir/built" ]; do sleep 1; done
    rc=0
    idle ./deploy/check-style.sh --tidy "$build_dir" >"$beside_dir/tidy.log" 2>&1 || rc=$?
    echo "$rc" >"$beside_dir/tidy.rc"
    write_cpu "$beside_dir/cpu"
  ) &
  beside_pid=$!
  set +m
}
beside_done() {
  local rc=0 tidy_rc build_rc=0 after=$SECONDS
  wait "$beside_pid" || true
  beside_pid=""
  cat "$beside_dir/tidy.log"
  tidy_rc=$(cat "$beside_dir/tidy.rc" 2>/dev/null || echo 1)
  if [ "$hardening" = 1 ]; then
    build_rc=$(cat "$beside_dir/hardening.rc" 2>/dev/null || echo 1)
    if [ "$build_rc" != 0 ]; then
      tail -n 60 "$beside_dir/hardening.log"
      echo "test.sh: the sanitizer build or tests failed (exit $build_rc)" >&2
    else
      grep -E '^test-hardening:|tests passed' "$beside_dir/hardening.log" || true
    fi
  fi
  printf 'beside\tat idle priority from the end of the install, %d s of it after ctest ended\n' $((SECONDS - after)) >>"$FCS_STAGE_TIMES"
  [ "$tidy_rc" = 0 ] || rc=1
  [ "$build_rc" = 0 ] || rc=1
  return "$rc"
}

export FCS_JOBS=$jobs FCS_STYLE_JOBS=${FCS_STYLE_JOBS:-$jobs}
stage install ./deploy/install-deps.sh
if [ "$quick" = 0 ] && [ "$beside" = 1 ]; then start_beside; fi
stage build configure_and_build
junit=$(cd "$build_dir" && pwd)/Testing/fcs-ctest-junit.xml
if [ "$quick" = 1 ]; then
  stage style ./deploy/check-style.sh --changed "$build_dir"
  stage ctest run_ctest -L "$quick_labels" "$@"
elif [ "$beside" = 1 ]; then
  touch "$beside_dir/built"
  stage style ./deploy/check-style.sh --format "$build_dir"
  stage ctest run_ctest "$@"
  # Its row's seconds: from the end of the install to the end of the last of them.
  beside_rc=0
  beside_done || beside_rc=$?
  note=$(parts_of style | grep -o 'clang-tidy[^,]*' || true)
  [ "$hardening" = 0 ] || note="$note, sanitizer $(parts_of hardening)"
  [ "$beside_rc" = 0 ] || note="FAILED; $note"
  stage_names+=("beside") stage_secs+=($((SECONDS - beside_start))) stage_cpus+=("$(cat "$beside_dir/cpu" 2>/dev/null || echo "?")")
  stage_notes+=("$note; $(parts_of beside)")
  [ "$beside_rc" = 0 ] || exit "$beside_rc"
  if [ "$hardening" = 1 ]; then
    # What the script says of this stage from here: the fuzzers (its build is up to date).
    sed -i '/^hardening\t/d' "$FCS_STAGE_TIMES"
    stage hardening ./deploy/test-hardening.sh --no-unit
  fi
else
  stage style ./deploy/check-style.sh "$build_dir"
  stage ctest run_ctest "$@"
  [ "$hardening" = 0 ] || stage hardening ./deploy/test-hardening.sh
fi
