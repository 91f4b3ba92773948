#!/usr/bin/env bash
# A Cyclone DDS reader joins a running deploy/launch.sh run exactly as docs/INTEROP.md says: the
# Cyclone configuration is the page's XML fragment (which must equal config/interop/cyclonedds.xml
# but for comments), the partition fcs.run.<DIR/run_id>, started once DIR/run_id exists, while the
# launcher runs under an identity it made itself; a second reader with the wildcard fcs.run.* beside
# it. Asserted, for both: Cyclone accepted every endpoint; every
# loop topic holds each step from its first sample to the run's last, once, with trace.csv's values
# (check_observed.py --joined); every service FINISHED; the run is fcs-sim's, byte for byte.
# usage: test_cyclone_joins_run.sh SCENARIO_NAME DOMAIN
# shellcheck source=tests/interop/lib.sh
source "$(dirname "$0")/lib.sh"
scenario_name=$1 domain=$2
unset FCS_RUN # the launcher picks the identity; the reader learns it from DIR/run_id
clean_shm_leftovers
scenario=$FCS_SOURCE_DIR/config/scenarios/$scenario_name.yaml
run_sim "$scenario" "$work/sim"

# The page's fragment, as a reader would copy it.
/usr/bin/python3 - "$FCS_SOURCE_DIR/docs/INTEROP.md" "$FCS_SOURCE_DIR/config/interop/cyclonedds.xml" \
  "$work/cyclonedds.xml" <<'PY' || fail "docs/INTEROP.md's Cyclone fragment"
import re, sys
import xml.etree.ElementTree as ET
page, shipped, out = sys.argv[1:]
blocks = re.findall(r"```xml\n(.*?)```", open(page).read(), re.S)
if len(blocks) != 1:
    sys.exit("%s: %d ```xml blocks, expected the one Cyclone fragment" % (page, len(blocks)))
canon = [ET.canonicalize(xml_data=t, strip_text=True) for t in (blocks[0], open(shipped).read())]
if canon[0] != canon[1]:
    sys.exit("%s's fragment differs from %s (comments aside)" % (page, shipped))
open(out, "w").write(blocks[0])
PY
export CYCLONEDDS_URI=file://$work/cyclonedds.xml

"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" 2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")
for _ in $(seq 1 100); do
  [[ -s $work/dds/run_id ]] && break
  sleep 0.1
done
[[ -s $work/dds/run_id ]] || fail "launch.sh wrote no $work/dds/run_id: $(cat "$work/launch.err")"
run_id=$(head -n 1 "$work/dds/run_id")
note "joining run $run_id"

# The run's partition, and the wildcard the page offers for every run on the domain.
mkdir -p "$work/cyclone" "$work/cyclone_any"
"$FCS_BIN_DIR/fcs-cyclone-observer" --domain "$domain" --out "$work/cyclone" --partition "fcs.run.$run_id" \
  --timeout-s 200 >"$work/observer.out" 2>"$work/observer.err" &
observer_pid=$!
background_pids+=("$observer_pid")
"$FCS_BIN_DIR/fcs-cyclone-observer" --domain "$domain" --out "$work/cyclone_any" --partition 'fcs.run.*' \
  --timeout-s 200 >"$work/observer_any.out" 2>"$work/observer_any.err" &
observer_any_pid=$!
background_pids+=("$observer_any_pid")
wait "$launch_pid" || { cat "$work/launch.err" >&2; fail "launch.sh exited non-zero (logs in $work/dds)"; }
wait_after_run "$observer_pid" observer
wait_after_run "$observer_any_pid" observer_any
cat "$work/observer.out"

for d in cyclone cyclone_any; do
  assert_cyclone_accepted_everything "$work/${d/cyclone/observer}.err"
  /usr/bin/python3 "$(dirname "$0")/check_observed.py" --joined "$work/$d" "$work/dds/trace.csv" ||
    fail "what Cyclone decoded ($d) is not the run's trace.csv from its first sample on"
done
assert_identical_runs "$work/sim" "$work/dds"
note "run $run_id joined from DIR/run_id: every step from the first matched sample on, identical to fcs-sim"
