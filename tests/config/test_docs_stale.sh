#!/usr/bin/env bash
# The staleness check of the generated pages fails when an input changes, and only then.
# usage: test_docs_stale.sh SOURCE_DIR
# In a committed copy of SOURCE_DIR's tree, for each generator (make-results, make-faults,
# make-campaigns, make-performance) and one input of its own: --check passes; a change to a file
# that is no input keeps it passing; a change to the input makes it fail naming the page and the generator; the
# generator refuses to make a page from the uncommitted input; committing the change leaves the
# page stale; restoring the input makes it current again. A change to the simulator's code makes
# the three pages flown with it stale (PERFORMANCE.md's inputs are the benchmarks, not the code
# they measure), and an input that names no file any more is an error.
set -uo pipefail
src=$(cd "$1" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_docs_stale_XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL (test_docs_stale): $*" >&2
  exit 1
}

# The tree as the checks see it: tracked and untracked files that git does not ignore.
repo=$work/repo
mkdir -p "$repo"
(cd "$src" && git ls-files -z --cached --others --exclude-standard |
  while IFS= read -r -d '' f; do [[ -f $f ]] && printf '%s\0' "$f"; done |
  tar -c --null -T - -f -) | tar -x -C "$repo" || fail "cannot copy $src"
git_() { git -C "$repo" -c user.name=test -c user.email=test@localhost "$@"; }
{ git_ init -q && git_ add -A && git_ commit -q -m copy; } || fail "cannot commit the copy"

# Each page of the copy stamped for the copy's inputs as its generator names them (INPUTS), as if
# just generated: whether the repository's own pages are current is config.generated_docs_current's
# question, not this test's.
/usr/bin/python3 - "$repo" <<'PY' || fail "cannot stamp the copy's pages"
import importlib.machinery, importlib.util, os, re, sys
repo = sys.argv[1]
sys.path.insert(0, os.path.join(repo, "tools"))
import docstamp
for gen in ("make-results", "make-faults", "make-campaigns", "make-performance"):
    loader = importlib.machinery.SourceFileLoader(gen.replace("-", "_"), os.path.join(repo, "tools", gen))
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    line = docstamp.stamp(repo, "tools/" + gen, module.INPUTS)
    path = os.path.join(repo, module.PAGE)
    text = open(path, encoding="utf-8").read()
    if docstamp.STAMP_RE.search(text):
        text = docstamp.STAMP_RE.sub(lambda m: line, text, count=1)
    else:
        title, rest = text.split("\n", 1)
        text = title + "\n\n" + line + "\n" + rest
    docstamp.write(path, text)
PY
git_ commit -q -am "stamp the pages" || fail "cannot commit the stamped pages"

# expect STATUS PATTERN CMD...: CMD exits STATUS and prints PATTERN (extended regex).
expect() {
  local status=$1 pattern=$2 out rc
  shift 2
  out=$("$@" 2>&1)
  rc=$?
  [[ $rc -eq $status ]] || fail "exit $rc, expected $status: $* said: $out"
  grep -qE -- "$pattern" <<<"$out" || fail "'$*' did not say /$pattern/: $out"
}

# generator page input, then the generator's options that run nothing (reuse earlier outputs)
for case in "make-results RESULTS config/scenarios/paper-deadzone.yaml --no-run" \
  "make-faults FAULTS config/allocators/wls.yaml --no-run" \
  "make-campaigns CAMPAIGNS config/campaigns/deadzone.yaml --no-run --no-bench" \
  "make-performance PERFORMANCE bench/loop/main.cpp --no-run"; do
  read -r gen page input no_run <<<"$case"
  read -r -a no_run <<<"$no_run"
  tool=$repo/tools/$gen
  [[ -f $repo/$input ]] || fail "$input is not in the tree"
  expect 0 "docs/$page.md is current" "$tool" --check
  echo "(not an input)" >>"$repo/docs/USAGE.md"
  expect 0 "docs/$page.md is current" "$tool" --check
  echo "# changed" >>"$repo/$input"
  expect 1 "docs/$page.md is stale: .*regenerate it with tools/$gen" "$tool" --check
  expect 1 "uncommitted changes in the inputs \($input\)" "$tool" "${no_run[@]}"
  git_ commit -q -am "change $input" || fail "cannot commit the change to $input"
  expect 1 "docs/$page.md is stale" "$tool" --check
  git_ revert --no-edit HEAD >/dev/null || fail "cannot revert the change to $input"
  expect 0 "docs/$page.md is current" "$tool" --check
  echo "$gen: current, stale after a change to $input, refuses to run on it uncommitted"
done

# The simulator's code is an input of every page.
core_file=$(cd "$repo" && git ls-files common/core | head -n 1)
[[ -n $core_file ]] || fail "no file under common/core"
echo "// changed" >>"$repo/$core_file"
for gen in make-results make-faults make-campaigns; do
  expect 1 "is stale" "$repo/tools/$gen" --check
done
git_ checkout -q -- "$core_file"

# An input renamed away is an error, not a smaller hash.
git_ mv config/campaigns "$repo/config/campaigns-renamed" || fail "cannot rename config/campaigns"
expect 1 "input 'config/campaigns' names no file" "$repo/tools/make-campaigns" --check
echo "test_docs_stale: a change to $core_file makes all three stale; a missing input is an error"
