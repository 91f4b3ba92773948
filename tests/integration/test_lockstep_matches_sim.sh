#!/usr/bin/env bash
# Lockstep across five processes gives fcs-sim's trace.csv and metrics.json, byte for byte (SPEC §8).
# A shortened fault scenario must still fly its faults (each onset inside the run), and one with
# fcs-fdir must still detect (metrics.json's fdir detections, inside the run).
# usage: test_lockstep_matches_sim.sh SCENARIO_NAME DOMAIN [DURATION_S]   (no duration: the full scenario)
source "$(dirname "$0")/lib.sh"
scenario_name=$1 domain=$2 duration_s=${3:-}
clean_shm_leftovers

if [[ -n $duration_s ]]; then
  scenario=$(short_scenario "$scenario_name" "$duration_s")
  # Every scheduled fault's onset (at_s) before the end of the shortened run.
  while read -r at_s; do
    assert_le "fault onset at_s in $scenario_name (the run lasts ${duration_s} s)" "$at_s" "$((duration_s - 1))"
  done < <(grep -oE 'at_s: *[0-9.]+' "$scenario" | grep -oE '[0-9.]+$')
else
  scenario=$FCS_SOURCE_DIR/config/scenarios/$scenario_name.yaml
fi
run_sim "$scenario" "$work/sim"
start=$SECONDS
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" ||
  fail "launch.sh exited $? (logs in $work/dds)"
note "lockstep run took $((SECONDS - start)) s wall"
assert_identical_runs "$work/sim" "$work/dds"
grep -h "steps (.* s sim) in" "$work/dds/plant.log" | sed 's/^.*plant: //'
if grep -q '^fdir:' "$scenario"; then
  /usr/bin/python3 - "$work/dds/metrics.json" <<'PY' || fail "no FDIR detection in the run: $(grep -A6 '"fdir"' "$work/dds/metrics.json")"
import json, sys
m = json.load(open(sys.argv[1]))
d = m["fdir"]["detections"]
assert d and all(0 <= x["detection_step"] < m["steps"] for x in d), d
print("fdir: " + ", ".join("%s %s at step %d" % (x["surface"], x["condition"], x["detection_step"]) for x in d))
PY
fi
note "trace.csv and metrics.json identical to fcs-sim's"
