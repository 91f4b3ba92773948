#!/usr/bin/env bash
# deploy/check-layers.py: the tree as it is keeps to its layers, and the check fails, naming the file
# and line, on an include that runs up a layer (the core including a node header) or reaches the
# service adapters from a tool.  usage: test_check_layers.sh SOURCE_DIR
set -uo pipefail
src=$1
check=$src/deploy/check-layers.py
fail() { echo "FAIL: $*" >&2; exit 1; }

/usr/bin/python3 "$check" --root "$src" || fail "the tree itself runs up a layer"

work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_layers_XXXXXX")
trap 'rm -rf "$work"' EXIT
(cd "$src" && git ls-files -z -- common services tools tests bench fuzz | xargs -0 cp --parents -t "$work") ||
  fail "cannot copy the tree"

# The core including a node header (what fcs/fdir.hpp did before Severity moved to fcs/events.hpp).
echo '#include "fcs/node/node.hpp"' >>"$work/common/core/include/fcs/fdir.hpp"
line=$(wc -l <"$work/common/core/include/fcs/fdir.hpp")
/usr/bin/python3 "$check" --root "$work" 2>"$work/out" && fail "an upward include in the core passed"
grep -q "^common/core/include/fcs/fdir.hpp:$line: includes fcs/node/node.hpp (node), above core" "$work/out" ||
  fail "the report does not name the file, the line and the layers: $(cat "$work/out")"

# A tool including a service adapter's header.
(cd "$src" && git show HEAD:common/core/include/fcs/fdir.hpp) >"$work/common/core/include/fcs/fdir.hpp"
mkdir -p "$work/services/plant/include/fcs/plant"
echo '#pragma once' >"$work/services/plant/include/fcs/plant/adapter.hpp"
echo '#include "fcs/plant/adapter.hpp"' >>"$work/tools/fcs-sim/main.cpp"
/usr/bin/python3 "$check" --root "$work" 2>"$work/out" && fail "a tool including a service adapter passed"
grep -q "^tools/fcs-sim/main.cpp:[0-9]*: includes fcs/plant/adapter.hpp (services), above tools" "$work/out" ||
  fail "the report does not name the tool's include: $(cat "$work/out")"
echo "check-layers: clean tree passes; an upward include and a tool reaching services/ fail, named"
