#!/usr/bin/env bash
# Every FCS process registers its topic types through fcs::dds::register_type (common/dds/src/type_support.cpp),
# the one place that keeps Fast DDS 2.9's non-conforming TypeInformation out of discovery
# (docs/INTEROP.md): a direct TypeSupport::register_type or DomainParticipant::register_type call
# anywhere else would put it back on the wire for that process's endpoints.
# usage: test_type_registration.sh   (FCS_SOURCE_DIR from ctest)
set -uo pipefail
: "${FCS_SOURCE_DIR:?}"
cd "$FCS_SOURCE_DIR" || exit 1
dirs=(services tools tests bench fuzz common)
sources=(--include='*.cpp' --include='*.hpp' --include='*.h')
# The one place itself is the exception.
direct=$(grep -rnE "${sources[@]}" '(\.|->)register_type[[:space:]]*\(' "${dirs[@]}" | grep -v '^common/dds/src/type_support.cpp:')
if [[ -n $direct ]]; then
  echo "FAIL: topic types registered without fcs::dds::register_type:" >&2
  echo "$direct" >&2
  exit 1
fi
uses=$(grep -rlE "${sources[@]}" 'fcs::dds::register_type[[:space:]]*\(' "${dirs[@]}" | sort | tr '\n' ' ')
echo "type registration: only through fcs::dds::register_type (in: $uses)"
[[ -n $uses ]] || { echo "FAIL: fcs::dds::register_type is used nowhere" >&2; exit 1; }
