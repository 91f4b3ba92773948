#!/usr/bin/env bash
# fcs-refly of a lockstep run recorded through deploy/launch.sh --record, with a bias injected by
# fcs-fault (due at 1 s) and controller.k1 set by fcs-param at a named step, both over the bus:
#   - without a what-if (the scenario from the recording's run manifest) the re-flight is the
#     plant's trace.csv and metrics.json byte for byte, and
#     comparison.json lists the fault at the step it took effect and the change at its step, the
#     flights not parting; fcs-sim of the scenario without them is another flight (so the two
#     events are what makes it equal);
#   - with --set controller.k1=VALUE the flights part, and the comparison names the step where the
#     two trace.csv files first differ;
#   - --controller baseline has the metrics of fcs-sim of the baseline scenario with the recorded
#     events; --allocator wls re-flies; a bad --set (unknown key, out of range) and an unknown preset
#     exit 2 with the reason. (The what-ifs fly --scenario, the same file as the manifest's.)
# usage: test_refly.sh DOMAIN
# shellcheck source=../integration/lib.sh
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
domain=$1
refly=$FCS_BIN_DIR/fcs-refly
key=controller.k1 value=3.5 at_step=1500 fault_at_s=1
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 3)
run_sim "$scenario" "$work/sim-plain"

# Both requests go out before the run starts (transient-local): the services have them from step 0.
run_id=refly-$$
"$FCS_BIN_DIR/fcs-param" set "$key=$value" --at-step "$at_step" --domain "$domain" --run "$run_id" \
  --scenario "$scenario" --timeout-s 120 >"$work/param.out" 2>&1 &
param_pid=$!
"$FCS_BIN_DIR/fcs-fault" inject --surface left_elevon --type bias --bias-deg 1 --at-s "$fault_at_s" \
  --domain "$domain" --run "$run_id" --scenario "$scenario" --timeout-s 120 >"$work/fault.out" 2>&1 &
fault_pid=$!
background_pids+=("$param_pid" "$fault_pid")
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --run "$run_id" --out "$work/dds" \
  --record "$work/run.mcap" >"$work/launch.log" 2>&1 || fail "launch.sh exited $?: $(tail -n 5 "$work/launch.log")"
wait "$param_pid" || fail "fcs-param exited $?: $(cat "$work/param.out")"
wait "$fault_pid" || fail "fcs-fault exited $?: $(cat "$work/fault.out")"
cmp -s "$work/sim-plain/trace.csv" "$work/dds/trace.csv" && fail "the fault and the change made no difference to the run"

# As it was, the scenario from the recording's run manifest: the plant's files, byte for byte.
"$refly" "$work/run.mcap" --out "$work/refly" --no-plots >"$work/refly.out" 2>&1 ||
  fail "fcs-refly exited $?: $(cat "$work/refly.out")"
cat "$work/refly.out"
assert_identical_runs "$work/dds" "$work/refly"
/usr/bin/python3 - "$work/refly/comparison.json" "$key" "$value" "$at_step" "$fault_at_s" <<'PY' || fail "comparison.json: $(cat "$work/refly/comparison.json")"
import json, sys
c = json.load(open(sys.argv[1]))
key, value, at_step, fault_at_s = sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
assert c["mode"] == "lockstep", c["mode"]
assert c["scenario_from"].startswith("the recording's run manifest (scenarios/paper-deadzone-3s.yaml"), c["scenario_from"]
f = c["faults"]
assert len(f) == 1 and f[0]["surface"] == "left_elevon" and f[0]["type"] == "bias", f
assert f[0]["step"] == round(fault_at_s / 0.001) and f[0]["at_s"] == fault_at_s, f
p = c["parameter_changes"]
assert len(p) == 1 and p[0]["key"] == key and p[0]["value"] == value and p[0]["step"] == at_step, p
t = c["parting"]
assert t["compared"] == "bitwise" and t["first_step"] is None and t["compared_steps"] == 3000, t
assert t["only_recorded"] == 0 and t["only_reflown"] == 0, t
PY
grep -q "The flights do not part: 3000 steps compared bit for bit" "$work/refly/comparison.md" ||
  fail "comparison.md does not say the flights do not part: $(cat "$work/refly/comparison.md")"
note "fcs-refly without changes reproduces the lockstep run byte for byte (fault at step 1000, $key at step $at_step)"

# A what-if: another gain from step 0. The flights part where the trace files first differ.
"$refly" "$work/run.mcap" --out "$work/what-if" --scenario "$scenario" --set "$key=2.5" >"$work/what-if.out" 2>&1 ||
  fail "fcs-refly --set exited $?: $(cat "$work/what-if.out")"
cmp -s "$work/dds/trace.csv" "$work/what-if/trace.csv" && fail "--set $key=2.5 made no difference"
differs_at_line=$(cmp "$work/dds/trace.csv" "$work/what-if/trace.csv" | awk '{ print $NF }')
expected_step=$((differs_at_line - 2))
part_step=$(json_number "$work/what-if/comparison.json" parting first_step)
[[ $part_step == "$expected_step" ]] ||
  fail "comparison.json says the flights part at step $part_step; the trace files first differ at step $expected_step"
grep -q "The flights part at step $expected_step " "$work/what-if/comparison.md" ||
  fail "comparison.md does not name step $expected_step: $(head -n 5 "$work/what-if/comparison.md")"
grep -q "| rms_alpha_deg |" "$work/what-if/comparison.md" || fail "comparison.md has no metric table"
if /usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null; then
  [[ -s $work/what-if/plots/states.png && -s $work/what-if/plots/surfaces.png ]] ||
    fail "no overlay plots: $(json_number "$work/what-if/comparison.json" plots)"
else
  grep -q "not drawn" "$work/what-if/comparison.md" || fail "comparison.md does not say the plots were not drawn"
fi
note "--set $key=2.5: the flights part at step $expected_step, as comparison.json and comparison.md say"

# Another controller, from the same events at the same steps: the metrics of fcs-sim of the
# baseline scenario with the recording's fault and change written into it.
baseline=$(short_scenario paper-deadzone-baseline 3)
with_events=${baseline%.yaml}-events.yaml
sed -e "s/^faults: .*/faults: [{surface: left_elevon, type: bias, at_s: $fault_at_s, bias_deg: 1}]/" "$baseline" >"$with_events"
echo "parameter_changes: [{step: $at_step, key: $key, value: $value}]" >>"$with_events"
run_sim "$with_events" "$work/sim-baseline"
"$refly" "$work/run.mcap" --out "$work/baseline" --scenario "$scenario" --no-plots --controller baseline \
  >"$work/baseline.out" 2>&1 || fail "fcs-refly --controller baseline exited $?: $(cat "$work/baseline.out")"
/usr/bin/python3 - "$work/sim-baseline/metrics.json" "$work/baseline/metrics.json" <<'PY' || fail "--controller baseline"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
a.pop("scenario"), b.pop("scenario")
assert a == b, f"fcs-sim of the baseline scenario with the events: {a}\nfcs-refly --controller baseline: {b}"
PY
"$refly" "$work/run.mcap" --out "$work/wls" --scenario "$scenario" --no-plots --allocator wls >"$work/wls.out" 2>&1 ||
  fail "fcs-refly --allocator wls exited $?: $(cat "$work/wls.out")"
[[ $(json_number "$work/wls/comparison.json" parting first_step) != None ]] || fail "--allocator wls: the flights do not part"
note "--controller baseline has the metrics of fcs-sim of the baseline scenario with the recorded events; --allocator wls re-flies"

refused() {  # REASON ARGS...: fcs-refly exits 2 saying REASON
  local want=$1 err rc
  shift
  err=$("$refly" "$work/run.mcap" --out "$work/refused" --no-plots "$@" 2>&1 >/dev/null)
  rc=$?
  [[ $rc -eq 2 && $err == *"$want"* ]] || fail "fcs-refly $*: exit $rc, '$err' (expected 2 and '$want')"
}
refused "unknown key 'controller.k9'" --scenario "$scenario" --set controller.k9=1
refused "controller.k1 must be a finite number > 0, got -1" --scenario "$scenario" --set controller.k1=-1
refused "unknown controllers preset 'fastest'" --scenario "$scenario" --controller fastest
note "bad what-ifs refused with the reason (exit 2)"
