#!/usr/bin/env bash
# Commands stopped mid-run (the allocator frozen with SIGSTOP) put the actuator_bank into fail-safe:
# it holds, then slews to the fail-safe positions within the surface_command deadline plus the hold
# time, reports it on fcs/surface_health, and follows commands again once they return (SIGCONT).
# usage: test_failsafe.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 6)
"$FCS_BIN_DIR/fcs-test-bus-probe" watch --domain "$domain" --scenario "$scenario" --duration-s 60 >"$work/watch.out" 2>&1 &
watch_pid=$!
background_pids+=("$watch_pid")
"$launch" --scenario "$scenario" --mode realtime --domain "$domain" --out "$work/rt" 2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")

# Wait for the loop to run, freeze the allocator for 1 s (below the 2 s liveliness lease), resume.
for _ in $(seq 1 300); do
  grep -q "all five services READY" "$work/rt/plant.log" 2>/dev/null && break
  sleep 0.1
done
grep -q "all five services READY" "$work/rt/plant.log" || fail "the run did not start"
sleep 2
allocator_pid=$(cat "$work/rt/allocator.pid")
kill -STOP "$allocator_pid"
sleep 1
kill -CONT "$allocator_pid"
wait "$launch_pid"
launch_rc=$?
kill -INT "$watch_pid" 2>/dev/null
wait "$watch_pid"
[[ $launch_rc -eq 0 ]] || { cat "$work/launch.err" >&2; fail "launch.sh exited $launch_rc"; }

log=$work/rt/actuator_bank.log
deadline_ms=$(sed -n 's/.*fail-safe after a missed surface_command deadline of \([0-9.]*\) ms plus a hold of \([0-9.]*\) ms.*/\1/p' "$log")
hold_ms=$(sed -n 's/.*fail-safe after a missed surface_command deadline of \([0-9.]*\) ms plus a hold of \([0-9.]*\) ms.*/\2/p' "$log")
[[ -n $deadline_ms && -n $hold_ms ]] || fail "actuator_bank did not report its fail-safe timing"
slewing=$(grep "fail-safe slewing" "$log" | head -n 1)
[[ -n $slewing ]] || fail "actuator_bank never slewed to the fail-safe positions"
silent_ms=$(sed -n 's/.*fail-safe slewing: \([0-9.]*\) ms without surface_command.*/\1/p' <<<"$slewing")
note "slewing after ${silent_ms} ms without commands (deadline ${deadline_ms} ms + hold ${hold_ms} ms)"
# Not before the deadline and the hold have passed; and no later than that plus the state ticks
# and scheduling delays of a loaded machine.
readonly scheduling_margin_ms=50
assert_ge "silence before slewing (ms)" "$silent_ms" "$(awk -v d="$deadline_ms" -v h="$hold_ms" 'BEGIN { print d + h }')"
assert_le "silence before slewing (ms)" "$silent_ms" \
  "$(awk -v d="$deadline_ms" -v h="$hold_ms" -v m="$scheduling_margin_ms" 'BEGIN { print d + h + m }')"
grep -q "fail-safe reached: every surface at its fail-safe position" "$log" || fail "the surfaces never reached fail-safe"
# Resumed after the slewing episode.
awk '/fail-safe slewing/ { s = 1 } s && /fail-safe ended: surface commands returned/ { found = 1 } END { exit !found }' "$log" ||
  fail "actuator_bank did not follow commands again after the fail-safe"
# Reported on the bus: surface_health with failsafe=1 at the fail-safe position, then healthy again.
grep -q "surface_health .* failsafe=1 .*detail=fail-safe: at the fail-safe position" "$work/watch.out" ||
  fail "surface_health never reported a surface at its fail-safe position"
grep -q "service_status actuator_bank FAILSAFE" "$work/watch.out" || fail "service_status never showed FAILSAFE"
awk '/failsafe=1/ { s = 1 } s && /failsafe=0 .*surface commands returned/ { found = 1 } END { exit !found }' "$work/watch.out" ||
  fail "surface_health did not report the return to normal"
note "fail-safe entered, reported and left as specified"
