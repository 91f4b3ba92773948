#!/usr/bin/env bash
# The test command: installs the Debian dependencies, builds (Release, warnings as errors; through
# ccache and Ninja when installed, deploy/cmake-args.sh), checks the
# style (deploy/check-style.sh: clang-format, clang-tidy) and runs every test through ctest.
# Works on a fresh Debian 12 machine as root (or with sudo). Usage: deploy/test.sh [extra ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
source deploy/cmake-args.sh

./deploy/install-deps.sh
build_dir=${FCS_BUILD_DIR:-build}
fcs_cmake_args "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DFCS_WERROR=ON "${FCS_CMAKE_ARGS[@]}"
cmake --build "$build_dir" -j2
./deploy/check-style.sh "$build_dir"
# Leftovers of killed DDS runs would let old shared-memory segments leak into new tests.
rm -rf /dev/shm/fastrtps_* /dev/shm/fast_datasharing* 2>/dev/null || true
ctest --test-dir "$build_dir" -j2 --output-on-failure "$@"
# Unit tests under ASan + UBSan, and the fuzz targets for a bounded time (own build dir, clang);
# FCS_HARDENING=0 skips them.
[ "${FCS_HARDENING:-1}" = 0 ] || ./deploy/test-hardening.sh
