#!/usr/bin/env bash
# FDIR in a realtime run (recorded): a stuck fault injected with fcs-fault while the loop runs, which
# only the actuator bank knows of, is detected by fcs-fdir from the surface positions; the detection
# is an fcs/event that fcs-monitor shows, fcs-record records, and metrics.json counts against the
# fault the bank reported (no false alarm, nothing missed). No service rejects a sample of this
# healthy run (events whose condition is a topic or a peer included), and every event fcs-monitor
# shows was published, every one published well before its snapshot shown.
# usage: test_fdir_realtime.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers

base=$(short_scenario paper-deadzone 9)
scenario=${base%.yaml}-fdir.yaml
sed -e "s/^reconfiguration: .*/reconfiguration: none\nfdir: default/" -e "s/^name: .*/name: paper-deadzone-9s-fdir/" \
  "$base" >"$scenario"
grep -q "^fdir: default" "$scenario" || fail "could not add fdir to $scenario"
# The monitor keeps every event of the run (events_shown well above what a run publishes).
services_config=$work/config/services-monitor.yaml
sed -e 's/^  events_shown: .*/  events_shown: 1000/' "$work/config/services.yaml" >"$services_config"
grep -q "^  events_shown: 1000" "$services_config" || fail "could not set monitor.events_shown"

launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain" --record "$work/rt.mcap"
grep -q "(and fdir)" "$work/rt/plant.log" || fail "the plant did not wait for fdir: $(grep READY "$work/rt/plant.log")"
# The right elevon freezes at t = 4 s (sim time), where the paper's p_ref step keeps it moving.
"$FCS_BIN_DIR/fcs-fault" inject --domain "$domain" --surface right_elevon --type stuck --at-s 4 --timeout-s 10 \
  >"$work/inject.out" 2>&1 || fail "fcs-fault inject exited non-zero: $(cat "$work/inject.out")"

# fcs-monitor shows the detection as an event, and the diagnosis on that surface.
detection_shown() {
  local rc=0
  "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" --services-config "$services_config" \
    >"$work/monitor.json" 2>"$work/monitor.err" || rc=$?
  # 3: nothing of FCS heard in this snapshot's window (a busy machine): the next one may.
  [[ $rc -eq 3 ]] && return 1
  [[ $rc -eq 0 ]] || fail "fcs-monitor exited $rc: $(cat "$work/monitor.err")"
  /usr/bin/python3 - "$work/monitor.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
ok = any(e["id"] == "fault_detected" and e["source"] == "fdir" and e["surface"] == "right_elevon" for e in m["events"])
ok = ok and m["surfaces"]["right_elevon"]["diagnosis"] not in (None, "healthy")
ok = ok and all(m["surfaces"][s]["diagnosis"] == "healthy" for s in m["surfaces"] if s != "right_elevon")
sys.exit(0 if ok else 1)
PY
}
wait_until 30 detection_shown || fail "fcs-monitor never showed the detection: $(cat "$work/monitor.json")"
note "fcs-monitor shows the fault_detected event and the diagnosis of right_elevon only"

wait "$launch_pid" || fail "launch.sh exited $?: $(tail -n 5 "$work/rt.err")"
launch_pid=""

# metrics.json: one detection on right_elevon, answering the injected fault, after its onset.
/usr/bin/python3 - "$work/rt/metrics.json" <<'PY' || fail "metrics.json fdir: $(grep -A12 '"fdir"' "$work/rt/metrics.json")"
import json, sys
f = json.load(open(sys.argv[1]))["fdir"]
assert not f["false_alarms"], f["false_alarms"]
assert not f["missed"], f["missed"]
d = f["detections"][0]
assert d["surface"] == "right_elevon" and d["injected"] == "stuck", d
assert d["detection_step"] >= d["injected_onset_step"] >= 4000, d
assert 0 <= d["latency_ms"] < 2000, d
print("fdir: %s detected at step %d, %.0f ms after the onset" % (d["condition"], d["detection_step"], d["latency_ms"]))
PY
grep -q "event fault_detected" "$work/rt/fdir.log" || fail "fdir did not log the event"

# The recording holds the event and the diagnosis.
"$FCS_BIN_DIR/fcs-export" "$work/rt.mcap" --out "$work/export" --topics fcs/event,fcs/surface_diagnosis,fcs/service_status \
  >"$work/export.out" 2>&1 || fail "fcs-export exited $?: $(cat "$work/export.out")"
first_file() { [[ -e $1 ]] && echo "$1"; }  # the first match of a glob, or nothing
events_csv=$(first_file "$work/export"/*event*.csv)
[[ -n $events_csv ]] || fail "no event CSV in $(ls "$work/export")"
grep -q ",fault_detected,error,fdir,[0-9]*,[0-9.]*,right_elevon,[a-z_]*," "$events_csv" ||
  fail "the recording has no fault_detected event for right_elevon: $(head -n 5 "$events_csv")"
diagnosis_csv=$(first_file "$work/export"/*surface_diagnosis*.csv)
[[ -n $diagnosis_csv && $(wc -l <"$diagnosis_csv") -gt 1000 ]] || fail "the recording has no diagnosis samples"
note "the recording holds the fault_detected event and $(($(wc -l <"$diagnosis_csv") - 1)) diagnosis samples"

# Nothing of this healthy run was rejected, by any service (each one's last status in the recording).
status_csv=$(first_file "$work/export"/*service_status*.csv)
[[ -n $status_csv ]] || fail "no service_status CSV in $(ls "$work/export")"
/usr/bin/python3 - "$status_csv" "$events_csv" "$work/monitor.json" <<'PY' || fail "rejections or events: see above"
import csv, json, sys
last = {}
for row in csv.DictReader(open(sys.argv[1])):
    last[row["service"]] = row
assert set(last) >= {"plant", "guidance", "controller", "allocator", "actuator_bank", "fdir"}, sorted(last)
for service, row in sorted(last.items()):
    rejected = {k: row[k] for k in row if k.startswith("rejected_") and row[k] not in ("0", "")}
    assert not rejected, f"{service} rejected samples of a healthy run: {rejected}"
published = [(r["source"], r["id"], int(r["step"])) for r in csv.DictReader(open(sys.argv[2]))]
shown = [(e["source"], e["id"], e["step"]) for e in json.load(open(sys.argv[3]))["events"]]
assert shown, "fcs-monitor showed no event"
missing = [e for e in shown if e not in published]
assert not missing, f"fcs-monitor showed events nobody published: {missing}"
latest = max(step for _, _, step in shown)
unseen = [e for e in published if e[2] < latest - 1000 and e not in shown]
assert not unseen, f"fcs-monitor left out events published a second before its snapshot: {unseen}"
print(f"rejected: 0 in every service; fcs-monitor showed {len(shown)} of the run's {len(published)} events")
PY
