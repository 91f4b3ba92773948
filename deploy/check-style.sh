#!/usr/bin/env bash
# Style gates of the test command:
#   1. clang-format (.clang-format) reports nothing on any tracked C/C++ file;
#   2. clang-tidy (.clang-tidy) reports nothing on the translation units of common/ and services/;
#   3. no include runs up a layer (deploy/check-layers.py, docs/ARCHITECTURE.md);
#   4. flake8 (.flake8) reports nothing on the tracked Python (*.py and python scripts);
#   5. shellcheck reports nothing on the tracked shell scripts (*.sh and bash/sh scripts).
# Usage: deploy/check-style.sh [BUILD_DIR]   (default: build)
# BUILD_DIR must be configured and built: clang-tidy reads its compile_commands.json and needs the
# IDL headers the build generates. Exit status: 0 clean, 1 a finding (listed above it), 2 usage.
# FCS_STYLE_JOBS sets the parallel jobs (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build_dir=${1:-build}
jobs=${FCS_STYLE_JOBS:-2}

# Version 14 by name when there: another version formats some constructs differently.
pick() { command -v "$1-14" || command -v "$1" || true; }
clang_format=$(pick clang-format)
clang_tidy=$(pick clang-tidy)
if [ -z "$clang_format" ] || [ -z "$clang_tidy" ] || ! command -v flake8 >/dev/null ||
  ! command -v shellcheck >/dev/null; then
  echo "check-style: needs clang-format, clang-tidy, flake8 and shellcheck (deploy/install-deps.sh installs them)" >&2
  exit 2
fi

if [ ! -f "$build_dir/compile_commands.json" ]; then
  echo "check-style: no $build_dir/compile_commands.json: configure and build first (deploy/test.sh does)" >&2
  exit 2
fi

status=0

log=$(mktemp)
trap 'rm -f "$log"' EXIT

# 1. Formatting. Nothing tracked is generated or vendored; a file that is goes in the exclusion here.
start=$SECONDS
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

# 2. Static analysis, on the translation units of common/ and services/ (not the generated IDL code).
start=$SECONDS
mapfile -t units < <(/usr/bin/python3 - "$build_dir/compile_commands.json" "$root" <<'EOF'
import json, os, sys
root = os.path.realpath(sys.argv[2])
for entry in json.load(open(sys.argv[1])):
    f = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if f.startswith((root + "/common/", root + "/services/")):
        print(f)
EOF
)
if [ ${#units[@]} -eq 0 ]; then
  echo "check-style: clang-tidy: no translation unit of common/ or services/ in $build_dir/compile_commands.json" >&2
  exit 2
fi
# Each unit's output in one piece (clang-tidy prints it at the end), so parallel units do not interleave.
if ! printf '%s\n' "${units[@]}" | sort -u |
    xargs -r -P "$jobs" -n 1 "$clang_tidy" -p "$build_dir" --quiet >"$log" 2>&1; then
  grep -vE '^[0-9]+ warnings? (generated|treated as errors)\.$|^Suppressed [0-9]+ warnings' "$log" >&2 || true
  echo "check-style: clang-tidy: findings above ($(grep -cE ': (warning|error): ' "$log" || true) diagnostics)" >&2
  status=1
else
  echo "check-style: clang-tidy: ${#units[@]} translation units clean ($((SECONDS - start)) s)"
fi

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
exit $status
