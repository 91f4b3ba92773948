#!/usr/bin/env bash
# A lockstep run over the processes with `fcs-param set KEY=VALUE --at-step K` equals fcs-sim of the
# same scenario with that change in its parameter_changes, byte for byte; the change was acknowledged
# with step K, is an event of the run, and the run differs from the unchanged one from step K on.
# usage: test_param_lockstep.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
key=controller.k1 value=3.5 at_step=1500
clean_shm_leftovers

# Bad requests are refused before anything joins the bus: exit 2 naming the key and the reason.
refused() {
  local want=$1 err
  shift
  err=$("$FCS_BIN_DIR/fcs-param" set "$@" --domain "$domain" --timeout-s 1 2>&1 >/dev/null)
  local rc=$?
  [[ $rc -eq 2 && $err == *"$want"* ]] || fail "fcs-param set $*: exit $rc, '$err' (expected 2 and '$want')"
}
refused "controller.k1 must be a finite number > 0, got -1" controller.k1=-1
refused "unknown key 'controller.k9'" controller.k9=1
refused "controller.k1 takes a number, got 'fast'" controller.k1=fast
refused "step_s is not tunable at run time" step_s=0.002

scenario=$(short_scenario paper-deadzone 3)
changed=${scenario%.yaml}-k1.yaml
cp "$scenario" "$changed"  # the same name: metrics.json names the scenario
echo "parameter_changes: [{step: $at_step, key: $key, value: $value}]" >>"$changed"
run_sim "$scenario" "$work/sim-unchanged"
run_sim "$changed" "$work/sim"

# The request goes out before the run starts (transient-local): the controller has it from its first step.
run_id=param-lockstep-$$
"$FCS_BIN_DIR/fcs-param" set "$key=$value" --at-step "$at_step" --json --domain "$domain" --run "$run_id" \
  --scenario "$scenario" --timeout-s 120 >"$work/param.json" 2>"$work/param.err" &
param_pid=$!
background_pids+=("$param_pid")
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --run "$run_id" --out "$work/dds" ||
  fail "launch.sh exited $? (logs in $work/dds)"
wait "$param_pid" || fail "fcs-param exited $?: $(cat "$work/param.err")"
/usr/bin/python3 - "$work/param.json" "$key" "$at_step" <<'PY' || fail "fcs-param's answer: $(cat "$work/param.json")"
import json, sys
a = json.load(open(sys.argv[1]))
assert a["key"] == sys.argv[2] and a["service"] == "controller", a
assert a["outcome"] == "scheduled" and a["step"] == int(sys.argv[3]), a
PY
grep -q "parameter $key = $value (was 1.5) from step $at_step (request " "$work/dds/controller.log" ||
  fail "the controller logged no change of $key at step $at_step"
assert_identical_runs "$work/sim" "$work/dds"
cmp -s "$work/sim-unchanged/trace.csv" "$work/dds/trace.csv" && fail "the change made no difference to the run"
differs_at=$(cmp "$work/sim-unchanged/trace.csv" "$work/dds/trace.csv" | awk '{ print $NF }')
[[ $differs_at -eq $((at_step + 2)) ]] || fail "the run parts from the unchanged one at trace line $differs_at, not $((at_step + 2))"
note "fcs-param set $key=$value --at-step $at_step over DDS equals fcs-sim with parameter_changes, byte for byte"
