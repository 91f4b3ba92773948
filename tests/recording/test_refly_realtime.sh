#!/usr/bin/env bash
# fcs-refly of a realtime run recorded through deploy/launch.sh --record, with controller.k1 set by
# fcs-param while the loop flies (realtime: in force from the next step, which the controller's
# acknowledgement names):
#   - comparison.json lists the change at the acknowledged step, re-flown from there;
#   - the re-flight reproduces the recorded flight: no step where alpha, beta, u or gamma differ by
#     more than refly.part_angle_tolerance_deg (p, q, r: part_rate_tolerance_deg_s), exit 0;
#   - without the change (fcs-sim of the scenario) the flight is another one, beyond those
#     tolerances: the change is what the re-flight reproduces.
# usage: test_refly_realtime.sh DOMAIN
# shellcheck source=../integration/lib.sh
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
domain=$1
key=controller.k1 value=3.5
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 4)
run_id=refly-rt-$$
launch_background "$work/dds" --scenario "$scenario" --mode realtime --domain "$domain" --run "$run_id" \
  --record "$work/run.mcap"
# A tenth of the run flown first, so that the change comes mid-flight.
wait_until 30 trace_has_rows "$work/dds/trace.csv" 400 || fail "the run did not reach step 400"
"$FCS_BIN_DIR/fcs-param" set "$key=$value" --json --domain "$domain" --run "$run_id" --scenario "$scenario" \
  --timeout-s 30 >"$work/param.json" 2>"$work/param.err" || fail "fcs-param exited $?: $(cat "$work/param.err")"
wait "$launch_pid" || fail "launch.sh exited $?: $(tail -n 5 "$work/dds.err")"
step=$(/usr/bin/python3 -c 'import json, sys; a = json.load(open(sys.argv[1]))
assert a["outcome"] == "applied" and a["service"] == "controller", a
print(a["step"])' "$work/param.json") || fail "fcs-param: $(cat "$work/param.json")"
[[ $step -ge 400 ]] || fail "the change was applied from step $step, before the run reached step 400"
note "fcs-param: $key = $value applied by the controller from step $step"

"$FCS_BIN_DIR/fcs-refly" "$work/run.mcap" --out "$work/refly" --no-plots >"$work/refly.out" 2>&1 ||
  fail "fcs-refly exited $? (4: the flights part): $(cat "$work/refly.out")"
cat "$work/refly.out"
/usr/bin/python3 - "$work/refly/comparison.json" "$key" "$value" "$step" <<'PY' || fail "comparison.json: $(cat "$work/refly/comparison.json")"
import json, sys
c = json.load(open(sys.argv[1]))
key, value, step = sys.argv[2], sys.argv[3], int(sys.argv[4])
assert c["mode"] == "realtime", c["mode"]
p = c["parameter_changes"]
assert len(p) == 1 and p[0]["key"] == key and p[0]["value"] == value and p[0]["step"] == step, p
t = c["parting"]
# Steps whose loop samples the recording lacks (a loaded machine) are not compared; most are.
assert t["compared"] == "tolerance" and t["first_step"] is None and t["compared_steps"] >= 3600, t
assert t["compared_steps"] + t["only_reflown"] >= 3999 and t["only_recorded"] == 0, t
PY
note "fcs-refly reproduces the realtime run within the tolerances, the change re-flown from step $step"

# The recorded flight without the change: fcs-sim of the scenario parts from it after that step.
run_sim "$scenario" "$work/sim-plain"
/usr/bin/python3 - "$work/refly/recorded/trace.csv" "$work/sim-plain/trace.csv" "$step" \
  "$("$FCS_BIN_DIR/fcs-config" get services "$FCS_SOURCE_DIR/config/services.yaml" refly.part_angle_tolerance_deg)" <<'PY' ||
import csv, math, sys
recorded, plain = ({int(r["step"]): r for r in csv.DictReader(open(p))} for p in sys.argv[1:3])
step, tolerance_deg = int(sys.argv[3]), float(sys.argv[4].split()[0])
worst = max(abs(float(recorded[k]["alpha_rad"]) - float(plain[k]["alpha_rad"])) * 180 / math.pi
            for k in recorded if k >= step and k in plain)
print("largest alpha difference from the flight without the change: %.4f deg" % worst)
assert worst > tolerance_deg, worst
PY
  fail "the recorded flight does not differ from the one without $key = $value"
