#!/usr/bin/env bash
# fcs-monitor --once --json on a realtime run: a service killed with SIGKILL shows not alive -- both
# to a monitor that saw it alive first (its status liveliness lapses) and to one started after the
# kill (never heard from) -- while the services still running show alive; a fault reported on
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
# A services config whose monitor listens long enough to see the kill and the 2 s lease lapse.
sed -e 's/^  discovery_s: .*/  discovery_s: 6/' "$FCS_SOURCE_DIR/config/services.yaml" >"$work/config/services-long.yaml"
grep -q "^  discovery_s: 6" "$work/config/services-long.yaml" || fail "could not set monitor.discovery_s"
monitor=$FCS_BIN_DIR/fcs-monitor

"$launch" --scenario "$scenario" --mode realtime --domain "$domain" --out "$work/rt" 2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")
for _ in $(seq 1 300); do
  grep -q "all five services READY" "$work/rt/plant.log" 2>/dev/null && break
  sleep 0.1
done
grep -q "all five services READY" "$work/rt/plant.log" || { cat "$work/launch.err" >&2; fail "the run did not start"; }
sleep 1

"$monitor" --once --json --domain "$domain" --services-config "$work/config/services-long.yaml" \
  >"$work/early.json" 2>"$work/early.err" &
early_pid=$!
background_pids+=("$early_pid")
sleep 2
kill -STOP "$launch_pid"
victim=guidance
kill -KILL "$(cat "$work/rt/$victim.pid")"
note "killed $victim"
sleep 1
"$FCS_BIN_DIR/fcs-test-health-probe" --domain "$domain" --services-config "$work/config/services.yaml" \
  --surface pitch_flap --duration-s 8 2>"$work/probe.err" &
background_pids+=("$!")
sleep 1
"$monitor" --once --json --domain "$domain" --services-config "$work/config/services.yaml" \
  >"$work/late.json" 2>"$work/late.err" || fail "fcs-monitor exited $?: $(cat "$work/late.err")"
running=()
for s in plant controller allocator actuator_bank; do
  kill -0 "$(cat "$work/rt/$s.pid")" 2>/dev/null && running+=("$s")
done
wait "$early_pid" || fail "the early fcs-monitor exited non-zero: $(cat "$work/early.err")"
note "still running after the snapshot: ${running[*]}"
kill -CONT "$launch_pid"
wait "$launch_pid"
note "launch.sh exited $? (the killed service fails the run)"

check() {
  /usr/bin/python3 -c '
import json, sys
file, victim, running = sys.argv[1], sys.argv[2], sys.argv[3].split()
kind = sys.argv[4]
d = json.load(open(file))
errors = []
svc = d["services"]
if svc[victim]["alive"]:
    errors.append("%s reported alive: %s" % (victim, svc[victim]))
for s in running:
    if not svc[s]["alive"]:
        errors.append("%s is running but reported not alive: %s" % (s, svc[s]))
    elif svc[s]["mode"] != "realtime":
        errors.append("%s mode %r" % (s, svc[s]["mode"]))
surf = d["surfaces"]
if kind == "early":
    for name, v in surf.items():
        if not isinstance(v["command_rad"], float) or not isinstance(v["position_rad"], float):
            errors.append("%s: no command/position %s" % (name, v))
if kind == "late":
    if surf["pitch_flap"]["fault"] != "stuck":
        errors.append("pitch_flap fault %r, expected stuck" % surf["pitch_flap"]["fault"])
    for name, v in surf.items():
        if name != "pitch_flap" and v["fault"] != "none":
            errors.append("%s fault %r, expected none" % (name, v["fault"]))
for e in errors:
    print(file + ": " + e)
sys.exit(1 if errors else 0)' "$@"
}
[[ ${#running[@]} -ge 1 ]] || fail "no service survived the kill: nothing to compare with"
check "$work/early.json" "$victim" "${running[*]}" early || { cat "$work/early.json" >&2; fail "early snapshot wrong"; }
check "$work/late.json" "$victim" "${running[*]}" late || { cat "$work/late.json" >&2; fail "late snapshot wrong"; }
note "the killed $victim shows not alive, ${running[*]} alive, the fault on pitch_flap"
