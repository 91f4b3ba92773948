#!/usr/bin/env bash
# A secure lockstep run (deploy/launch.sh --secure, the keystore of the security_keystores fixture:
# every participant authenticated, ENCRYPT governance) equals fcs-sim byte for byte; so does one
# recorded by fcs-record as the recorder identity. With an FDIR scenario the fdir identity and the
# plant's readers of fcs/event and fcs/surface_health are granted too (the bus table's), and its
# metrics.json `fdir` is fcs-sim's.
# usage: test_secure_lockstep.sh KEYSTORE DOMAIN [SCENARIO_NAME]
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
keystore=$1 domain=$2 scenario_name=${3:-paper-deadzone}
scenario=$(short_scenario "$scenario_name" 10)
run_sim "$scenario" "$work/sim"
start=$SECONDS
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --secure "$keystore" \
  --record "$work/run.mcap" 2>"$work/launch.err" ||
  { cat "$work/launch.err" >&2; fail "launch.sh --secure exited non-zero (logs in $work/dds)"; }
assert_identical_runs "$work/sim" "$work/dds"
grep -q "recorded $work/run.mcap" "$work/launch.err" || fail "fcs-record (recorder identity) recorded nothing"
note "secure lockstep run of $scenario_name (recorded): identical to fcs-sim, $((SECONDS - start)) s wall"
