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

# Wait for the loop to run (the plant's status on the bus), freeze the allocator for 1 s (below the
# 2 s liveliness lease), resume.
watch=$work/watch.out
for _ in $(seq 1 300); do
  grep -q "^service_status plant RUNNING" "$watch" 2>/dev/null && break
  sleep 0.1
done
grep -q "^service_status plant RUNNING" "$watch" || fail "the run did not start (no RUNNING plant on fcs/service_status)"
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

# Everything below is read off the bus (the watch probe's lines), not the services' logs.
entered=$(grep -m 1 "^event failsafe_entered source=actuator_bank" "$watch")
[[ -n $entered ]] || fail "actuator_bank published no failsafe_entered event"
deadline_ms=$(sed -n 's/.*(deadline \([0-9.]*\) ms): holding the last command for \([0-9.]*\) ms.*/\1/p' <<<"$entered")
hold_ms=$(sed -n 's/.*(deadline \([0-9.]*\) ms): holding the last command for \([0-9.]*\) ms.*/\2/p' <<<"$entered")
[[ -n $deadline_ms && -n $hold_ms ]] || fail "the failsafe_entered event names no deadline and hold: $entered"
slewing=$(grep -m 1 "^surface_health .* failsafe=1 .*detail=fail-safe: slewing" "$watch")
[[ -n $slewing ]] || fail "surface_health never reported a surface slewing to its fail-safe position"
recv_ns=$(sed -n 's/.* recv_ns=\([0-9]*\) last_command_ns=\([0-9]*\) .*/\1/p' <<<"$slewing")
last_command_ns=$(sed -n 's/.* recv_ns=\([0-9]*\) last_command_ns=\([0-9]*\) .*/\2/p' <<<"$slewing")
[[ -n $recv_ns && ${last_command_ns:-0} -gt 0 ]] || fail "no surface command was seen before the slewing: $slewing"
silent_ms=$(awk -v a="$recv_ns" -v b="$last_command_ns" 'BEGIN { printf "%.1f", (a - b) / 1e6 }')
note "slewing after ${silent_ms} ms without commands (deadline ${deadline_ms} ms + hold ${hold_ms} ms)"
# Not before the deadline and the hold have passed; and no later than that plus the state ticks
# and scheduling delays of a loaded machine. The watch receives the last command and the health
# sample a few hundred microseconds apart from the bank: reception_margin_ms covers that.
readonly scheduling_margin_ms=50 reception_margin_ms=2
assert_ge "silence before slewing (ms)" "$silent_ms" \
  "$(awk -v d="$deadline_ms" -v h="$hold_ms" -v m="$reception_margin_ms" 'BEGIN { print d + h - m }')"
assert_le "silence before slewing (ms)" "$silent_ms" \
  "$(awk -v d="$deadline_ms" -v h="$hold_ms" -v m="$scheduling_margin_ms" 'BEGIN { print d + h + m }')"
grep -q "^surface_health .* failsafe=1 .*detail=fail-safe: at the fail-safe position" "$watch" ||
  fail "surface_health never reported a surface at its fail-safe position"
grep -q "^service_status actuator_bank FAILSAFE" "$watch" || fail "service_status never showed FAILSAFE"
# Resumed after the episode: the failsafe_exited event, then healthy surfaces again.
awk '/^event failsafe_entered/ { s = 1 } s && /^event failsafe_exited source=actuator_bank/ { found = 1 } END { exit !found }' "$watch" ||
  fail "actuator_bank published no failsafe_exited event after the fail-safe"
awk '/failsafe=1/ { s = 1 } s && /failsafe=0 .*surface commands returned/ { found = 1 } END { exit !found }' "$watch" ||
  fail "surface_health did not report the return to normal"
note "fail-safe entered, reported and left as specified"
