#!/usr/bin/env bash
# Run isolation under security counts only authenticated participants (docs/SECURITY.md, Denial of
# service). Before a secured lockstep run starts, two participants that never authenticate with it
# announce themselves as the plant of an older run on its domain: one without credentials, one with
# an identity of a foreign CA (it has an identity token, so its announcement looks secure). The
# secured run starts anyway and equals fcs-sim. Control: the same announcement by an identity of
# the run's own keystore (it authenticates) still makes the secured services refuse to start
# (exit 2, "already carries run"), as one loop per domain wants.
# usage: test_secure_isolation.sh FORGE_STATUS KEYSTORES_DIR DOMAIN
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
forge=$1 keystores=$2 domain=$3
keystore=$keystores/keystore
scenario=$(short_scenario paper-deadzone 5)
run_sim "$scenario" "$work/sim"

# announce NAME KEYSTORE IDENTITY: a participant "plant" of run intruder-$$, started now; sets announced_pid.
announce() {
  "$forge" "$2" "$3" plant "$domain" "intruder-$$" 300 --announce-only >"$work/$1.out" 2>&1 &
  announced_pid=$!
  background_pids+=("$announced_pid")
}
# announcing NAME: waits until announcer NAME's participant is up.
announcing() { wait_for 30 "announcer $1 up" grep -q "^forge_status: announcing" "$work/$1.out"; }
announce plain - plant
plain_pid=$announced_pid
announce foreign "$keystores/foreign" plant
foreign_pid=$announced_pid
announcing plain
announcing foreign
kill -0 "$plain_pid" "$foreign_pid" || fail "an announcer ended early: $(cat "$work/plain.out" "$work/foreign.out")"
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --secure "$keystore" \
  --run "secured-$$" 2>"$work/launch.err" ||
  { grep -h "already carries" "$work"/dds/*.log >&2; fail "the secured run did not start beside unauthenticated announcements"; }
assert_identical_runs "$work/sim" "$work/dds"
kill "$plain_pid" "$foreign_pid" 2>/dev/null

# Control: an authenticated participant of an older run is another loop on the domain.
announce genuine "$keystore" plant
announcing genuine
rc=0
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/refused" --secure "$keystore" \
  --run "secured2-$$" 2>"$work/refused.err" || rc=$?
[[ $rc -ne 0 ]] || fail "a secured run started beside an authenticated loop of another run"
grep -q "already carries run intruder-$$" "$work"/refused/*.log ||
  fail "the refusal does not name the other run: $(tail -n 5 "$work/refused.err")"
note "unauthenticated announcements of another run ignored by a secured run; an authenticated one still refused"
