#!/usr/bin/env bash
# docs/CONFIG.md is what the schema generates: test_docs_current.sh FCS_CONFIG DOC
set -uo pipefail
fcs_config=$1 doc=$2
generated=$(mktemp "${TMPDIR:-/tmp}/fcs_config_doc_XXXXXX")
trap 'rm -f "$generated"' EXIT
"$fcs_config" schema >"$generated" || { echo "FAIL: $fcs_config schema exited $?" >&2; exit 1; }
if ! diff -u "$doc" "$generated" >&2; then
  echo "FAIL: $doc differs from the schema (common/config/src/schema.cpp); regenerate it with" \
    "'cmake --build build --target config-doc' and commit it" >&2
  exit 1
fi
echo "test_docs_current: $doc matches the schema ($(grep -c '^| `' "$doc") keys)"
