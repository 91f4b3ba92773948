# shellcheck shell=bash
# Sourced by deploy/test.sh and deploy/test-hardening.sh: what every build of the test command is
# configured with. fcs_cmake_args BUILD_DIR sets the array FCS_CMAKE_ARGS:
#   - ccache (deploy/install-deps.sh) as the C/C++ compiler launcher when it is installed, so that a
#     rebuild after a small change, a second build directory or a second clone on this machine
#     compiles only what changed; set to none when it is not (a launcher cached by an earlier
#     configure must not outlive the program). CCACHE_BASEDIR (default: the checkout) makes the
#     cached commands relative to it, so that clones at other paths share the entries;
#   - Ninja when it is installed and BUILD_DIR is new (a configured directory keeps its generator):
#     it schedules compiles across targets, so two cores stay busy, and checks a no-op build in
#     milliseconds.
fcs_cmake_args() {
  local dir=$1 root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  FCS_CMAKE_ARGS=()
  if command -v ccache >/dev/null 2>&1; then
    FCS_CMAKE_ARGS+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
  else
    FCS_CMAKE_ARGS+=(-DCMAKE_C_COMPILER_LAUNCHER= -DCMAKE_CXX_COMPILER_LAUNCHER=)
  fi
  if [ ! -f "$dir/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
    FCS_CMAKE_ARGS+=(-G Ninja)
  fi
}

# What ccache did for one build: fcs_ccache_log FILE exports CCACHE_STATSLOG=FILE (ccache appends
# each compile's counters to it, so builds running side by side count apart); fcs_ccache_counts
# FILE prints its hits and compiles ("0 0" without ccache).
fcs_ccache_log() {
  : >"$1"
  # Absolute: ccache runs in the build's subdirectories.
  CCACHE_STATSLOG=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
  export CCACHE_STATSLOG
}
fcs_ccache_counts() {
  awk '$1 == "direct_cache_hit" || $1 == "preprocessed_cache_hit" { h++ } $1 == "cache_miss" { m++ }
       END { print h + 0, m + 0 }' "$1" 2>/dev/null || echo 0 0
}
