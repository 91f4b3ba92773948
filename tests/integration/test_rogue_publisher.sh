#!/usr/bin/env bash
# A rogue participant publishing NaN/Inf and out-of-range samples, for the step the run is on, on
# every loop topic, and payloads that do not deserialize at all on two of them, changes nothing (lockstep output still fcs-sim's, byte for byte); every reader
# rejects and counts them, and the counts reach the plant over fcs/service_status.
# usage: test_rogue_publisher.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 3)
run_sim "$scenario" "$work/sim"
"$launch" --scenario "$scenario" --domain "$domain" --out "$work/dds" 2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")
"$FCS_BIN_DIR/fcs-test-bus-probe" rogue --domain "$domain" --scenario "$scenario" --duration-s 30 --period-ms 2 \
  >"$work/rogue.out" 2>&1 &
rogue_pid=$!
background_pids+=("$rogue_pid")
wait "$launch_pid"
launch_rc=$?
kill -INT "$rogue_pid" 2>/dev/null
wait "$rogue_pid"
cat "$work/rogue.out"
[[ $launch_rc -eq 0 ]] || { cat "$work/launch.err" >&2; fail "launch.sh exited $launch_rc"; }
grep -q "published [1-9]" "$work/rogue.out" || fail "the rogue published nothing"
grep -q "and [1-9][0-9]* malformed payloads" "$work/rogue.out" || fail "the rogue published no malformed payloads"

assert_identical_runs "$work/sim" "$work/dds"
note "output identical to fcs-sim's despite the rogue"

# Each service rejected samples on every topic it reads: both kinds, by name, in its own log ...
check_rejections() {  # service topic...
  local service=$1 t
  shift
  for t in "$@"; do
    grep -q "rejected fcs/$t sample (non_finite)" "$work/dds/$service.log" ||
      fail "$service did not reject a non-finite fcs/$t sample"
    grep -q "rejected fcs/$t sample (out_of_range)" "$work/dds/$service.log" ||
      fail "$service did not reject an out-of-range fcs/$t sample"
  done
}
check_rejections guidance aircraft_state
check_rejections controller aircraft_state reference
check_rejections allocator virtual_command
check_rejections actuator_bank surface_command
check_rejections plant reference virtual_command surface_command surface_state
# ... and in the counters each published on fcs/service_status, which the plant collected at the end.
for s in guidance controller allocator actuator_bank; do
  line=$(grep "plant: $s final: FINISHED" "$work/dds/plant.log") || fail "no final status of $s at the plant"
  nf=$(sed -n 's/.*non_finite=\([0-9]*\).*/\1/p' <<<"$line")
  oor=$(sed -n 's/.*out_of_range=\([0-9]*\).*/\1/p' <<<"$line")
  [[ $nf -gt 0 && $oor -gt 0 ]] || fail "$s reported non_finite=$nf out_of_range=$oor over service_status"
  note "$s: non_finite=$nf out_of_range=$oor (service_status)"
done
grep -q "plant final: deadline misses 0, rejected [1-9]" "$work/dds/plant.log" || fail "the plant counted no rejections"
# Payloads that do not even deserialize (aircraft_state, surface_command) are dropped and counted by
# the services that read those topics, and none of them crashed (the run completed above).
for s in guidance controller actuator_bank; do
  line=$(grep "plant: $s final: FINISHED" "$work/dds/plant.log")
  mal=$(sed -n 's/.*malformed=\([0-9]*\).*/\1/p' <<<"$line")
  [[ ${mal:-0} -gt 0 ]] || fail "$s reported malformed=${mal:-none} over service_status"
  note "$s: malformed=$mal (service_status)"
done
grep -q "rejected [0-9]* malformed sample" "$work/dds/plant.log" || fail "the plant logged no malformed sample"
