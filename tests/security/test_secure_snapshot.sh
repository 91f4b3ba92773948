#!/usr/bin/env bash
# A secure snapshot that sees the run: on a secured realtime run, `fcs-monitor --keystore --once`
# shows all five services alive on five tries out of five, because it waits (bounded,
# monitor.secure_wait_s) until the participants it discovered have authenticated and their statuses
# arrived. It runs at the services' priority (chrt -f at realtime_fifo_priority, docs/SECURITY.md): on two loaded cores the
# secured loop's SCHED_FIFO threads starve a normal-priority monitor's endpoint handshakes. A sixth try, with a participant of a foreign CA
# announcing itself in the run, still shows the five and names the one that never authenticated.
# usage: test_secure_snapshot.sh FORGE_STATUS KEYSTORES_DIR DOMAIN
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
forge=$1 keystores=$2 domain=$3
keystore=$keystores/keystore
run=snapshot-$$
scenario=$(short_scenario paper-deadzone 400)  # outlasts the checks on a loaded machine; stopped at the end
launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain" --secure "$keystore" --run "$run"

# snapshot NAME: fcs-monitor --once --json into NAME.json; prints the services it saw alive.
snapshot() {
  chrt -f "$fifo_priority" "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" --keystore "$keystore" --run "$run" \
    >"$work/$1.json" 2>"$work/$1.err" || fail "fcs-monitor ($1) exited $?: $(tail -n 2 "$work/$1.err")"
  /usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))
print(" ".join(sorted(n for n, v in s["services"].items() if v["alive"])))' "$work/$1.json"
}
field() { /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$work/$1.json" "$2"; }

all_five="actuator_bank allocator controller guidance plant"
for try in 1 2 3 4 5; do
  seen=$(snapshot "try$try")
  [[ $seen == "$all_five" ]] || fail "try $try of 5 saw '$seen' alive (after $(field "try$try" window_s) s)"
  [[ $(field "try$try" unauthenticated) == "[]" ]] || fail "try $try: unauthenticated $(field "try$try" unauthenticated)"
  note "try $try: all five alive after $(field "try$try" window_s) s"
done

kill -0 "$launch_pid" 2>/dev/null || fail "the run ended before the checks did"
"$forge" "$keystores/foreign" plant intruder "$domain" "$run" 120 --announce-only >"$work/intruder.out" 2>&1 &
background_pids+=("$!")
wait_for 30 "the intruder announcing" grep -q "^forge_status: announcing" "$work/intruder.out"
seen=$(snapshot intruder)
[[ $seen == "$all_five" ]] || fail "with an unauthenticated intruder the monitor saw '$seen' alive"
[[ $(field intruder unauthenticated) == "['intruder (run $run)']" ]] ||
  fail "the intruder is not named as unauthenticated: $(field intruder unauthenticated)"
grep -q "never authenticated within .*: intruder (run $run)" "$work/intruder.err" ||
  fail "no report on stderr: $(cat "$work/intruder.err")"
note "five of five secure snapshots saw all five services; the intruder was named as never authenticated"
