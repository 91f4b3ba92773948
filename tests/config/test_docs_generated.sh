#!/usr/bin/env bash
# The generated pages are current and dated only by their stamps: test_docs_generated.sh SOURCE_DIR GENERATOR...
# Each GENERATOR's --check (tools/GENERATOR: its page's recorded inputs hash equals the tree's), and
# no date (YYYY-MM-DD) in docs/*.md outside a generated stamp line.
set -uo pipefail
src=$1
shift
status=0
for gen in "$@"; do
  "$src/tools/$gen" --check || status=1
done
if dates=$(grep -n '20[0-9][0-9]-[01][0-9]-[0-3][0-9]' "$src"/docs/*.md | grep -v '<!-- stamp: '); then
  echo "FAIL: dates in reference pages (history goes to the commit messages; figures name their code):" >&2
  echo "$dates" >&2
  status=1
fi
exit $status
