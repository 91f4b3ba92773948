#!/usr/bin/env bash
# One loop cannot break another. A lockstep run on DOMAIN, and once it has flown 500 steps a second
# deploy/launch.sh on the same domain (a mistake anyone makes on a shared network):
#   1. the second launch refuses: exit 2, naming the domain and the running run;
#   2. the first run flies on untouched: its trace equals fcs-sim's byte for byte;
#   3. the first run's services say what they ignored (the second run's participants).
# usage: test_second_loop.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
scenario=$(short_scenario paper-deadzone 8)
run_sim "$scenario" "$work/sim"

launch_background "$work/first" --scenario "$scenario" --mode lockstep --domain "$domain"
wait_for 30 "the first run flying 500 steps" trace_has_rows "$work/first/trace.csv" 500
kill -0 "$launch_pid" 2>/dev/null || fail "the first run ended before the second launch (scenario too short)"
first_run=$(cat "$work/first/run_id")

"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/second" 2>"$work/second.err"
rc=$?
[[ $rc -eq 2 ]] || { cat "$work/second.err" >&2; fail "the second launch exited $rc, expected 2"; }
grep -q "domain $domain already carries run $first_run" "$work/second.err" ||
  fail "the second launch did not name the running run: $(tail -n 3 "$work/second.err")"

wait "$launch_pid" || { cat "$work/first.err" >&2; fail "the first run failed"; }
assert_identical_runs "$work/sim" "$work/first"
ignored=$(grep -ohE "participants of other runs ignored: [0-9]+" "$work/first/plant.log" | grep -oE '[0-9]+$')
[[ ${ignored:-0} -ge 1 ]] || fail "the first run's plant reports no ignored participant of the second run"
note "second launch refused (exit 2); first run $first_run identical to fcs-sim, its plant ignored $ignored participants"
