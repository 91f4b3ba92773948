#!/usr/bin/env bash
# Style gates of the test command:
#   1. clang-format (.clang-format) reports nothing on any tracked C/C++ file;
#   2. clang-tidy (.clang-tidy) reports nothing on the translation units of common/ and services/;
#      with --changed (deploy/test.sh --quick) only on those changed against the upstream branch
#      (committed since the merge base, staged, unstaged or untracked): a changed source itself, and
#      for a changed header the units that include it.
#   3. no include runs up a layer (deploy/check-layers.py, docs/ARCHITECTURE.md);
#   4. flake8 (.flake8) reports nothing on the tracked Python (*.py and python scripts);
#   5. shellcheck reports nothing on the tracked shell scripts (*.sh and bash/sh scripts).
#   3 to 5 run with the format gate.
# Usage: deploy/check-style.sh [--format | --tidy] [--changed] [BUILD_DIR]   (default: build)
# --format or --tidy runs that gate alone (default: both; deploy/test.sh runs clang-tidy beside ctest).
# BUILD_DIR must be configured and built: clang-tidy reads its compile_commands.json and needs the
# IDL headers the build generates. Exit status: 0 clean, 1 a finding (listed above it), 2 usage.
# FCS_STYLE_JOBS sets the parallel jobs (default 2). The upstream branch: FCS_STYLE_BASE, else the
# branch's upstream (@{upstream}), else origin/main, main, origin/master or master, the first there.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
changed_only=0 run_format=1 run_tidy=1
while [ $# -gt 0 ]; do
  case $1 in
    --changed) changed_only=1 ;;
    --format) run_tidy=0 ;;
    --tidy) run_format=0 ;;
    -*) echo "usage: $0 [--format | --tidy] [--changed] [BUILD_DIR]" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done
[ $# -le 1 ] || { echo "usage: $0 [--format | --tidy] [--changed] [BUILD_DIR]" >&2; exit 2; }
build_dir=${1:-build}
jobs=${FCS_STYLE_JOBS:-2}
# For deploy/test.sh's table of where the time went.
report() { if [ -n "${FCS_STAGE_TIMES:-}" ]; then printf 'style\t%s\n' "$1" >>"$FCS_STAGE_TIMES"; fi; }

# Version 14 by name when there: another version formats some constructs differently.
pick() { command -v "$1-14" || command -v "$1" || true; }
clang_format=$(pick clang-format)
clang_tidy=$(pick clang-tidy)
if [ -z "$clang_format" ] || [ -z "$clang_tidy" ] || ! command -v flake8 >/dev/null ||
  ! command -v shellcheck >/dev/null; then
  echo "check-style: needs clang-format, clang-tidy, flake8 and shellcheck (deploy/install-deps.sh installs them)" >&2
  exit 2
fi

if [ "$run_tidy" = 1 ] && [ ! -f "$build_dir/compile_commands.json" ]; then
  echo "check-style: no $build_dir/compile_commands.json: configure and build first (deploy/test.sh does)" >&2
  exit 2
fi

status=0

log=$(mktemp)
trap 'rm -f "$log"' EXIT

# 1. Formatting. Nothing tracked is generated or vendored; a file that is goes in the exclusion here.
start=$SECONDS
if [ "$run_format" = 1 ]; then
  mapfile -d '' sources < <(git ls-files -z -- '*.c' '*.h' '*.cpp' '*.hpp')
  if ! printf '%s\0' "${sources[@]}" |
      xargs -0 -r -P "$jobs" -n 16 "$clang_format" --dry-run --Werror >"$log" 2>&1; then
    # One line per file (clang-format reports every place, with the source line).
    grep -oE '^[^:]+:[0-9]+:[0-9]+: (warning|error): ' "$log" | cut -d: -f1 | sort | uniq -c |
      awk '{ printf "  %s: %d places\n", $2, $1 }' >&2
    grep -E ': (fatal )?error: ' "$log" | grep -v 'code should be clang-formatted' >&2 || true
    echo "check-style: clang-format: the files above are not formatted; fix with" \
         "git ls-files -z '*.c' '*.h' '*.cpp' '*.hpp' | xargs -0 $clang_format -i" >&2
    status=1
  else
    echo "check-style: clang-format: ${#sources[@]} files formatted ($((SECONDS - start)) s)"
  fi
  report "clang-format $((SECONDS - start)) s"
  # 3. The layers.
  /usr/bin/python3 "$root/deploy/check-layers.py" --root "$root" || status=1

  # Tracked files by extension, or extension-less ones whose #! line names the interpreter.
  scripts() {  # scripts EXTENSION SHEBANG_REGEX
    git ls-files -z | while IFS= read -r -d '' f; do
      [[ -f $f ]] || continue
      if [[ $f == *."$1" ]] || { [[ $(basename "$f") != *.* ]] && head -n 1 "$f" | grep -qE "^#!.*($2)"; }; then
        printf '%s\0' "$f"
      fi
    done
  }

  # 4. Python (Debian's flake8, settings in .flake8).
  mapfile -d '' python < <(scripts py 'python')
  if flake8 "${python[@]}" >"$log" 2>&1; then
    echo "check-style: flake8: ${#python[@]} Python files clean"
  else
    cat "$log" >&2
    echo "check-style: flake8: findings above" >&2
    status=1
  fi

  # 5. Shell (sourced libraries followed from each script's directory).
  mapfile -d '' shell < <(scripts sh 'bash|/sh')
  if shellcheck -x -P SCRIPTDIR -f gcc "${shell[@]}" >"$log" 2>&1; then
    echo "check-style: shellcheck: ${#shell[@]} shell scripts clean"
  else
    cat "$log" >&2
    echo "check-style: shellcheck: findings above" >&2
    status=1
  fi
fi
[ "$run_tidy" = 1 ] || exit $status

# 2. Static analysis, on the translation units of common/ and services/ (not the generated IDL code).
start=$SECONDS
changed=()
scope="translation units"
if [ "$changed_only" = 1 ]; then
  base=${FCS_STYLE_BASE:-}
  if [ -z "$base" ]; then
    base=$(git rev-parse --abbrev-ref --symbolic-full-name '@{upstream}' 2>/dev/null) || base=""
  fi
  if [ -z "$base" ]; then
    for ref in origin/main main origin/master master; do
      if git rev-parse -q --verify "$ref^{commit}" >/dev/null; then base=$ref; break; fi
    done
  fi
  [ -n "$base" ] || { echo "check-style: --changed: no upstream branch (set FCS_STYLE_BASE)" >&2; exit 2; }
  merge_base=$(git merge-base HEAD "$base") || { echo "check-style: --changed: no merge base of HEAD and $base" >&2; exit 2; }
  mapfile -t changed < <({ git diff --name-only --diff-filter=d "$merge_base" --; git ls-files --others --exclude-standard; } |
                         grep -E '^(common|services)/.*\.(c|h|cpp|hpp)$' | sort -u)
  scope="translation units changed against $base"
fi
# The units: every translation unit of common/ and services/ in the build's database. A unity batch
# (CMake UNITY_BUILD: the libraries' sources compile in batches, in the build directory) is analysed
# whole, as it compiles: its sources are parsed once, and clang-tidy reports what it finds in each
# of them (HeaderFilterRegex covers common/*/src). Each line: the unit, then "unity" or "source".
mapfile -t units < <(/usr/bin/python3 - "$build_dir/compile_commands.json" "$root" "$changed_only" "${changed[@]}" <<'EOF'
import json, os, re, sys
root = os.path.realpath(sys.argv[2])
changed_only = sys.argv[3] == "1"
changed = [os.path.join(root, f) for f in sys.argv[4:]]
ours = (root + "/common/", root + "/services/")
units = {}  # unit -> the sources it compiles
for entry in json.load(open(sys.argv[1])):
    f = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if re.search(r"/Unity/unity_[0-9]+_cxx\.cxx$", f):
        sources = [os.path.realpath(x) for x in re.findall(r'^#include "([^"]+)"', open(f).read(), re.M)]
        if sources and all(x.startswith(ours) for x in sources):
            units[f] = sources
    elif f.startswith(ours):
        units[f] = [f]
if changed_only:
    picked = {u for u, sources in units.items() if any(x in changed for x in sources)}
    # A header: the units that include it, by the name they include it with (the part after
    # include/, or its file name next to the sources).
    for h in (f for f in changed if f.endswith((".h", ".hpp"))):
        name = h.split("/include/", 1)[1] if "/include/" in h else os.path.basename(h)
        pattern = re.compile(r'#\s*include\s*"([^"]*/)?' + re.escape(name) + '"')
        picked |= {u for u, sources in units.items()
                   if any(pattern.search(open(x, errors="replace").read()) for x in sources)}
    units = {u: units[u] for u in picked}
for u in sorted(units):
    print(u, "unity" if units[u] != [u] else "source")
EOF
)
if [ ${#units[@]} -eq 0 ]; then
  if [ "$changed_only" = 1 ]; then
    echo "check-style: clang-tidy: no $scope"
    report "clang-tidy: no unit changed"
    exit $status
  fi
  echo "check-style: clang-tidy: no translation unit of common/ or services/ in $build_dir/compile_commands.json" >&2
  exit 2
fi
# Each unit's output in one piece (clang-tidy prints it at the end), so parallel units do not interleave.
# A batch includes its sources as .cpp files by design: bugprone-suspicious-include is off for it
# only (it still holds every source of ours to include headers alone), and clang is told not to
# mind the GCC-only warning option the batched libraries compile with (common/CMakeLists.txt).
# shellcheck disable=SC2317  # called by xargs, through bash -c
tidy_one() {  # UNIT unity|source
  local extra=()
  [ "$2" = unity ] && extra=(--checks=-bugprone-suspicious-include --extra-arg=-Wno-unknown-warning-option)
  "$clang_tidy" -p "$build_dir" --quiet "${extra[@]}" "$1"
}
export -f tidy_one
export clang_tidy build_dir
n_sources=0 n_batches=0
for u in "${units[@]}"; do
  if [ "${u##* }" = unity ]; then n_batches=$((n_batches + 1)); else n_sources=$((n_sources + 1)); fi
done
if ! printf '%s\n' "${units[@]}" | xargs -r -P "$jobs" -n 2 bash -c 'tidy_one "$@"' tidy_one >"$log" 2>&1; then
  grep -vE '^[0-9]+ warnings? (generated|treated as errors)\.$|^Suppressed [0-9]+ warnings' "$log" >&2 || true
  echo "check-style: clang-tidy: findings above ($(grep -cE ': (warning|error): ' "$log" || true) diagnostics)" >&2
  status=1
else
  echo "check-style: clang-tidy: ${#units[@]} $scope clean ($n_batches unity batches and $n_sources single sources; $((SECONDS - start)) s)"
fi
report "clang-tidy $((SECONDS - start)) s (${#units[@]} units: $n_batches unity batches and $n_sources single sources)"
exit $status
