#!/usr/bin/env bash
# One more field in idl/fcs.idl, and nothing else: fcs-idlgen and fastddsgen are run on a copy of the
# IDL with a double at the end of SurfaceState, and what they generate is compiled with the node's
# field table and tested (extra_field_probe.cpp) -- the cheap form of rebuilding the tree with the
# field; and the fuzz seeds fcs-idlgen makes from fuzz/seeds follow it. usage: test_extra_field.sh SOURCE_DIR IDLGEN CXX INCLUDE_DIRS LIBS [SANITIZER_FLAGS]
#   INCLUDE_DIRS, LIBS, SANITIZER_FLAGS: ';'-separated (CMake lists); the flags the libraries were
#   built with (the sanitizer build's), so that the probe links against them
set -uo pipefail
src=$1 idlgen=$2 cxx=$3 includes=$4 libs=$5 sanitizer=${6:-}
fail() { echo "FAIL: $*" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_idl_extra_XXXXXX")
trap 'rm -rf "$work"' EXIT

# The copy: extra_probe_rad appended to SurfaceState's members.
/usr/bin/python3 - "$src/idl/fcs.idl" "$work/fcs.idl" <<'PY' || fail "cannot add the field to the copy"
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"struct SurfaceState \{.*?\n(  \};)", text, re.S)
assert m, "no SurfaceState in the IDL"
line = "    double extra_probe_rad;            // a field only this test adds (rad)\n"
open(sys.argv[2], "w").write(text[:m.start(1)] + line + text[m.start(1):])
PY

mkdir -p "$work/fastddsgen/fcs/idl" "$work/bus" "$work/dds"
# Without -typeobject: the probe registers no type objects, and fcs.cxx then needs none.
fastddsgen -replace -d "$work/fastddsgen/fcs/idl" "$work/fcs.idl" >"$work/fastddsgen.log" 2>&1 ||
  fail "fastddsgen failed: $(cat "$work/fastddsgen.log")"
"$idlgen" --idl "$work/fcs.idl" --bus "$work/bus" --dds "$work/dds" || fail "fcs-idlgen failed on the copy"
grep -q "extra_probe_rad" "$work/bus/fcs/bus/types.hpp" || fail "the plain SurfaceState lacks the field"

include_flags=(-I "$work/bus" -I "$work/dds" -I "$work/fastddsgen")
IFS=';' read -r -a dirs <<<"$includes"
for d in "${dirs[@]}"; do include_flags+=(-I "$d"); done
IFS=';' read -r -a lib_list <<<"$libs"
sanitizer_flags=()
[[ -z $sanitizer ]] || IFS=';' read -r -a sanitizer_flags <<<"$sanitizer"
"$cxx" -std=c++17 -O0 -w "${sanitizer_flags[@]}" "${include_flags[@]}" -o "$work/probe" \
  "$src/tests/idlgen/extra_field_probe.cpp" "$work/bus/bus_types.cpp" "$work/dds/dds_types.cpp" \
  "$src/common/node/src/fields.cpp" "$work/fastddsgen/fcs/idl/fcs.cxx" "$work/fastddsgen/fcs/idl/fcsPubSubTypes.cxx" \
  "${lib_list[@]}" -lfastrtps -lfastcdr >"$work/compile.log" 2>&1 ||
  fail "what the generators made of the copy does not compile: $(head -40 "$work/compile.log")"
"$work/probe" "$work/fcs.idl" || fail "the probe of the extra field failed"

# The fuzz seeds follow: SurfaceState's seed of the copy is one double longer (the field zero), the
# other topics' seeds unchanged.
"$idlgen" --idl "$src/idl/fcs.idl" --seeds "$src/fuzz/seeds" --seeds-out "$work/seeds-now" || fail "seeds of idl/fcs.idl"
"$idlgen" --idl "$work/fcs.idl" --seeds "$src/fuzz/seeds" --seeds-out "$work/seeds-extra" || fail "seeds of the copy"
now=$(stat -c %s "$work/seeds-now/idl_surface_state/typical.bin")
extra=$(stat -c %s "$work/seeds-extra/idl_surface_state/typical.bin")
((extra == now + 8)) || fail "the surface_state seed: $now bytes, $extra with the extra double (expected $((now + 8)))"
cmp -s "$work/seeds-now/idl_reference/typical.bin" "$work/seeds-extra/idl_reference/typical.bin" ||
  fail "the reference seed changed with a field of SurfaceState"
"$idlgen" --idl "$work/fcs.idl" --dump-seed fcs::msg::SurfaceState "$work/seeds-extra/idl_surface_state/typical.bin" |
  grep -qx "extra_probe_rad 0" || fail "the surface_state seed of the copy does not hold extra_probe_rad 0"

# A bad seed is refused naming its file and line.
mkdir -p "$work/bad"
printf 'type fcs::msg::Reference\nno_such_leaf 1\n' >"$work/bad/reference.seed"
"$idlgen" --idl "$src/idl/fcs.idl" --seeds "$work/bad" --seeds-out "$work/bad-out" 2>"$work/bad.err" &&
  fail "a seed naming no leaf was accepted"
grep -q "reference.seed:2: no leaf no_such_leaf in fcs::msg::Reference" "$work/bad.err" ||
  fail "the bad seed's error: $(cat "$work/bad.err")"
echo "idlgen.extra_field: the generated layer and the fuzz seeds follow a field added to the IDL"
