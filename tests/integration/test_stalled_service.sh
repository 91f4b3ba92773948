#!/usr/bin/env bash
# A service that stops answering in lockstep (frozen with SIGSTOP) ends the run: the plant exits
# non-zero naming the step and what it waited for, and the launcher names the frozen service.
# usage: test_stalled_service.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 20)
"$launch" --scenario "$scenario" --domain "$domain" --out "$work/dds" 2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")
for _ in $(seq 1 300); do
  grep -q "all five services READY" "$work/dds/plant.log" 2>/dev/null && break
  sleep 0.1
done
sleep 1
kill -STOP "$(cat "$work/dds/controller.pid")"
wait "$launch_pid"
rc=$?
cat "$work/launch.err"
[[ $rc -ne 0 ]] || fail "launch.sh exited 0 although the controller was frozen"
grep -qE "plant .*(went silent|stalled at step [0-9]+).*controller" "$work/dds/plant.log" ||
  fail "the plant did not name the controller"
grep -qE "waiting for .*fcs/virtual_command \(from controller\)|waited [0-9.]+ ms for .*fcs/virtual_command \(from controller\)" \
  "$work/dds/plant.log" || fail "the plant did not say what step it waited for"
grep -q "launch: failed: plant (exit 4): .*controller" "$work/launch.err" || fail "the launcher did not name the cause"
note "stall detected and named"
