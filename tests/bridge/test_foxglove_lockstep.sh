#!/usr/bin/env bash
# The official Foxglove client against fcs-bridge during lockstep runs (paper-deadzone, 10 s):
#   run A: one client offering foxglove.websocket.v1;
#   run B: one client offering foxglove.sdk.v1, and a second client that subscribes to everything
#          and then stops reading its socket for the whole run.
# Each client receives every advertised channel (fcs-fault publishes a fault on fcs/fault_command
# during the run, due after its end so the run is not changed) and its decoded aircraft_state,
# reference, surface_command and surface_state equal trace.csv step for step (js/check-live.js),
# from step 0 or, when discovery was slow, from a step in the run's first half (the services do not
# wait for the bridge, and on a loaded machine matching one writer can take half a second: over
# 2000 lockstep steps) on to the last.
# The stalled client is told it lost its oldest messages, and the loop is not slowed: run B's
# lockstep wall time within 1.5 x run A's + 1 s (a blocked DDS side would stall the run: the
# plant gives up after lockstep_step_timeout_ms).
# usage: test_foxglove_lockstep.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
scenario=$(fdir_scenario paper-deadzone 10)  # FDIR, and a fault it detects: events and diagnoses
start_bridge bridge
url=ws://127.0.0.1:$bridge_port

# run_lockstep NAME SUBPROTOCOL stall|nostall: sets wall_s.
run_lockstep() {
  local name=$1 subprotocol=$2 stall=$3
  fly_with_clients "$name" lockstep "$stall" --require-drops --subprotocol "$subprotocol" \
    --trace "$out/$name/trace.csv" --max-first-step 5000
  wall_s=$(plant_wall_s "$out/$name")
  [[ -n $wall_s ]] || fail "run $name: no wall time in plant.log"
}

run_lockstep A foxglove.websocket.v1 nostall
wall_a=$wall_s
run_lockstep B foxglove.sdk.v1 stall
wall_b=$wall_s
stop_bridge bridge
grep "left:" "$out/bridge.log"
note "lockstep wall time: ${wall_a} s with one client, ${wall_b} s with a stalled client too"
assert_le "lockstep wall time with the stalled client (s)" "$wall_b" "$(awk -v a="$wall_a" 'BEGIN { print 1.5 * a + 1 }')"
printf '{"lockstep_wall_s_one_client": %s, "lockstep_wall_s_with_stalled_client": %s}\n' "$wall_a" "$wall_b" \
  >"$out/timing.json"
note "both subprotocols: every channel, trace.csv step for step; the stalled client did not slow the loop"
