#!/usr/bin/env bash
# A generated doc is what fcs-config generates now: test_docs_current.sh FCS_CONFIG DOC [schema|bus]
# (docs/CONFIG.md from the config schema, docs/BUS.md from the bus table).
set -uo pipefail
fcs_config=$1 doc=$2 what=${3:-schema}
generated=$(mktemp "${TMPDIR:-/tmp}/fcs_config_doc_XXXXXX")
trap 'rm -f "$generated"' EXIT
"$fcs_config" "$what" >"$generated" || { echo "FAIL: $fcs_config $what exited $?" >&2; exit 1; }
if ! diff -u "$doc" "$generated" >&2; then
  echo "FAIL: $doc differs from what 'fcs-config $what' generates; regenerate it with" \
    "'cmake --build build --target $([ "$what" = bus ] && echo bus-doc || echo config-doc)' and commit it" >&2
  exit 1
fi
echo "test_docs_current: $doc matches 'fcs-config $what' ($(grep -c '^| `' "$doc") rows)"
