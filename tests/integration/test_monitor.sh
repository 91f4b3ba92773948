#!/usr/bin/env bash
# fcs-monitor --once --json on a realtime run. Before the kill: all five services alive, in realtime
# mode, with surface commands and positions. After `kill -9 guidance`: guidance not alive; every
# other service either alive, or not alive in a terminal state whose detail names guidance, or
# already exited and unknown (the plant fails the run when a peer goes silent and the others
# follow it); and a fault reported on
# fcs/surface_health shows on that surface and no other.
# The fault is published by fcs-test-health-probe (a surface_health sample as the actuator_bank
# sends it), not injected through fcs-fault and the actuator_bank.
# The launcher is frozen (SIGSTOP) while the killed service is observed, so that it does not stop
# the others at once; it is resumed before the end and then stops the run as it would.
# usage: test_monitor.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
launch_pid=""
trap '[[ -n $launch_pid ]] && kill -CONT "$launch_pid" 2>/dev/null; cleanup; clean_shm_leftovers' EXIT

scenario=$(short_scenario paper-deadzone 30)
monitor=$FCS_BIN_DIR/fcs-monitor

launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain"

# snapshot NAME: fcs-monitor --once --json into NAME.json.
snapshot() {
  "$monitor" --once --json --domain "$domain" --services-config "$work/config/services.yaml" \
    >"$work/$1.json" 2>"$work/$1.err" || fail "fcs-monitor exited $?: $(cat "$work/$1.err")"
}
# The services of the run that have exited (the frozen launcher does not reap: an exited service
# is a zombie).
exited_services() {
  local s state
  for s in plant controller allocator actuator_bank; do
    state=$(awk '{ print $3 }' "/proc/$(cat "$work/rt/$s.pid")/stat" 2>/dev/null)
    [[ -z $state || $state == Z ]] && echo "$s"
  done
}
# Until the snapshot is right (bounded): the loop flying before the kill; after it, guidance gone,
# the others failed naming it or exited, and the probe's fault shown.
snapshot_before_ok() { snapshot before && check "$work/before.json" "$victim" before >/dev/null; }
snapshot_after_ok() {
  snapshot after
  exited=$(exited_services | tr '\n' ' ')
  check "$work/after.json" "$victim" after "$exited" >/dev/null
}
check() {
  /usr/bin/python3 -c '
import json, sys
file, victim, kind = sys.argv[1], sys.argv[2], sys.argv[3]
exited = sys.argv[4].split() if len(sys.argv) > 4 else []
d = json.load(open(file))
errors = []
svc, surf = d["services"], d["surfaces"]
if kind == "before":
    for s, v in svc.items():
        if not v["alive"] or v.get("mode") != "realtime":
            errors.append("%s not alive in realtime mode: %s" % (s, v))
    for name, v in surf.items():
        if not isinstance(v["command_rad"], (int, float)) or not isinstance(v["position_rad"], (int, float)):
            errors.append("%s: no command/position %s" % (name, v))
else:
    if svc[victim]["alive"]:
        errors.append("%s reported alive: %s" % (victim, svc[victim]))
    for s, v in svc.items():
        if s == victim or v["alive"]:
            continue
        if v["state"] == "UNKNOWN" and s in exited:
            continue  # it failed after guidance and exited before this monitor heard from it
        if v["state"] not in ("FAILED", "STOPPED") or victim not in v.get("detail", ""):
            errors.append("%s not alive without naming %s: %s" % (s, victim, v))
    if surf["pitch_flap"]["fault"] != "stuck":
        errors.append("pitch_flap fault %r, expected stuck" % surf["pitch_flap"]["fault"])
    for name, v in surf.items():
        if name != "pitch_flap" and v["fault"] != "none":
            errors.append("%s fault %r, expected none" % (name, v["fault"]))
for e in errors:
    print(file + ": " + e)
sys.exit(1 if errors else 0)' "$@"
}
victim=guidance
wait_until 20 snapshot_before_ok ||
  { check "$work/before.json" "$victim" before; cat "$work/before.json" >&2; fail "snapshot before the kill wrong"; }
kill -STOP "$launch_pid"
kill -KILL "$(cat "$work/rt/$victim.pid")"
note "killed $victim"
"$FCS_BIN_DIR/fcs-test-health-probe" --domain "$domain" --services-config "$work/config/services.yaml" \
  --surface pitch_flap --duration-s 30 2>"$work/probe.err" &
background_pids+=("$!")
# A service failing after guidance may be tearing down (status writer gone) during a snapshot: it
# passes once it has exited.
exited=""
wait_until 25 snapshot_after_ok ||
  { check "$work/after.json" "$victim" after "$exited"; cat "$work/after.json" >&2; fail "snapshot after the kill wrong"; }
kill -CONT "$launch_pid"
wait "$launch_pid"
note "launch.sh exited $? (the killed service fails the run)"
note "before: all five alive; after: $victim not alive, the others alive or failed naming it; the fault on pitch_flap"
