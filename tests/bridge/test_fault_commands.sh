#!/usr/bin/env bash
# Fault commands published by a Foxglove client (js/fault-client.js) through fcs-bridge, before
# lockstep runs of paper-deadzone (9 s) start; each run's trace.csv is compared byte for byte with
# fcs-sim's:
#   1. --allow-fault-commands, bad commands only (an unknown surface, an angle outside the limits):
#      each refused with a status naming why; the trace is fcs-sim's paper-deadzone (nothing changed).
#   2. --allow-fault-commands, the stuck left elevon at 8 s of fault-stuck-left-elevon.yaml:
#      published, accepted by actuator_bank (status), and the trace is fcs-sim's run of that
#      fault scenario (the actuator bank applied it exactly as the scenario's fault).
#   3. without the flag, the same command: refused (client publishing is off); fcs-sim's paper-deadzone.
# usage: test_fault_commands.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
base=$(short_scenario paper-deadzone 9)
faulty=$(short_scenario fault-stuck-left-elevon 9)
run_sim "$base" "$out/sim-base"
run_sim "$faulty" "$out/sim-fault"
cmp -s "$out/sim-base/trace.csv" "$out/sim-fault/trace.csv" && fail "the fault scenario's trace equals the base one's"

# case NAME COMMANDS_JSON: publishes the commands, then runs the base scenario; statuses in $out/NAME.json.
case_run() {
  local name=$1 client rc=0
  printf '%s\n' "$2" >"$out/$name-commands.json"
  node_bg "$name-client" fault-client.js --url "ws://127.0.0.1:$bridge_port" --commands "$out/$name-commands.json" \
    --ready "$out/$name.ready" --done "$out/$name.done" --out "$out/$name.json"
  client=$node_pid
  wait_for_file "$out/$name.ready" 30 "$client" || fail "$name: the commands were not answered: $(cat "$out/$name-client.log")"
  "$launch" --scenario "$base" --mode lockstep --domain "$domain" --out "$out/$name" 2>"$out/$name-launch.log" ||
    fail "$name: the run failed: $(tail -3 "$out/$name-launch.log")"
  touch "$out/$name.done"
  wait "$client" || rc=$?
  cat "$out/$name-client.log"
  [[ $rc -eq 0 ]] || fail "$name: the fault client failed"
}
# has_status NAME LEVEL TEXT: a status of that level containing TEXT.
has_status() {
  /usr/bin/python3 -c '
import json, sys
statuses = json.load(open(sys.argv[1]))
sys.exit(0 if any(s["level"] == int(sys.argv[2]) and sys.argv[3] in s["message"] for s in statuses) else 1)' \
    "$out/$1.json" "$2" "$3" || fail "$1: no status of level $2 with '$3' (got: $(cat "$out/$1.json"))"
}
same_trace() {
  cmp "$out/$1/trace.csv" "$out/$2/trace.csv" || fail "$1: trace.csv differs from $2's"
}

stuck='{"surface": "left_elevon", "type": "stuck", "at_s": 8}'
start_bridge bridge-allowed --allow-fault-commands --scenario "$base"
case_run bad '[{"surface": "left_elevonx", "type": "stuck", "at_s": 8}, {"surface": "left_elevon", "type": "stuck", "angle_deg": 80, "at_s": 8}]'
has_status bad 2 "fault command refused: unknown surface 'left_elevonx'"
has_status bad 2 "is outside the surface's limits"
same_trace bad sim-base
note "bad fault commands refused with the reason; the run is unchanged"

case_run allowed "[$stuck]"
has_status allowed 0 "(stuck on left_elevon) published"
has_status allowed 0 "actuator_bank accepted fault command"
same_trace allowed sim-fault
note "the client's stuck fault was applied by actuator_bank: trace.csv equals fcs-sim's fault-stuck-left-elevon"
stop_bridge bridge-allowed

start_bridge bridge-off --scenario "$base"
case_run off "[$stuck]"
has_status off 2 "client publishing is off"
has_status off 2 "client message refused: client publishing is off (fcs-bridge --allow-fault-commands"
same_trace off sim-base
stop_bridge bridge-off
note "without --allow-fault-commands the command is refused with a status and the run is unchanged"
