#!/usr/bin/env bash
# Lockstep across five processes gives fcs-sim's trace.csv and metrics.json, byte for byte (SPEC §8).
# usage: test_lockstep_matches_sim.sh SCENARIO_NAME DOMAIN [DURATION_S]   (no duration: the full scenario)
source "$(dirname "$0")/lib.sh"
scenario_name=$1 domain=$2 duration_s=${3:-}
clean_shm_leftovers

if [[ -n $duration_s ]]; then
  scenario=$(short_scenario "$scenario_name" "$duration_s")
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
note "trace.csv and metrics.json identical to fcs-sim's"
