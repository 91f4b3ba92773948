#!/usr/bin/env bash
# Who may do what on a secure realtime run (docs/SECURITY.md), every check against the same run:
#   1. a participant without credentials (fcs-monitor, fcs-fault without --keystore) discovers none
#      of the services, and its fault command changes nothing (no actuator_bank answers: exit 1);
#   2. an identity from a foreign CA (its own keystore) fails authentication: it discovers nobody;
#   3. fcs-fault --identity monitor, a valid identity without the publish grant, is refused by
#      access control; fcs-fault as operator (its default) is acknowledged;
#   4. afterwards the actuator bank applied exactly one fault command, the operator's;
#   6. fcs-param set as monitor (no grant to publish fcs/parameter_request) or with a service's key
#      (guidance: none to read its acknowledgements either) is refused by access control; as operator the controller applies it,
#      and that change is the only one it applied.
#   5. a permissions document with a broken signature is refused at start (exit 2, naming it).
# The tools run SCHED_FIFO at the services' priority (chrt -f at realtime_fifo_priority): on two cores the encrypted
# realtime loop's SCHED_FIFO threads would otherwise starve their authentication handshakes.
# usage: test_secure_access.sh KEYSTORES_DIR DOMAIN
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
keystores=$1 domain=$2
keystore=$keystores/keystore
scenario=$(short_scenario paper-deadzone 20)
launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain" --secure "$keystore" \
  --run secure-access

# snapshot NAME ARGS...: fcs-monitor --once --json into NAME.json; prints the services it saw alive.
snapshot() {
  local name=$1
  shift
  chrt -f "$fifo_priority" "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" "$@" >"$work/$name.json" 2>"$work/$name.err" ||
    fail "fcs-monitor ($name) exited $?: $(tail -n 2 "$work/$name.err")"
  /usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))
print(" ".join(sorted(n for n, v in s["services"].items() if v["alive"])))' "$work/$name.json"
}
fault_base=(chrt -f "$fifo_priority" "$FCS_BIN_DIR/fcs-fault" inject --domain "$domain" --scenario "$scenario")
fault=("${fault_base[@]}" --timeout-s 2)

# The monitor identity of the run's keystore sees all five (so that the checks below can fail).
# (Twice at most: five authentication handshakes may outlast one discovery window on a loaded machine.)
all_five="actuator_bank allocator controller guidance plant"
seen=$(snapshot monitor --keystore "$keystore" --run secure-access)
[[ $seen == "$all_five" ]] || seen=$(snapshot monitor --keystore "$keystore" --run secure-access)
[[ $seen == "$all_five" ]] || fail "the monitor identity saw '$seen'"
# 1. No credentials.
seen=$(snapshot plain)
[[ -z $seen ]] || fail "fcs-monitor without credentials saw: $seen"
rc=0
"${fault[@]}" --run secure-access --surface right_elevon --type float >"$work/plain-fault.out" 2>&1 || rc=$?
[[ $rc -eq 1 ]] || fail "fcs-fault without credentials exited $rc, expected 1: $(cat "$work/plain-fault.out")"
# 2. A foreign CA, listening beside the checks below: its snapshot waits out the monitor's whole
# secure_wait_s for handshakes that never complete (the run must outlive its discovery window).
snapshot foreign --keystore "$keystores/foreign" --run secure-access >"$work/foreign.seen" &
foreign_pid=$!
# 3. Access control.
rc=0
"${fault[@]}" --keystore "$keystore" --identity monitor --surface pitch_flap --type float >"$work/monitor-fault.out" 2>&1 ||
  rc=$?
[[ $rc -ne 0 ]] || fail "fcs-fault --identity monitor was not refused"
grep -q "refused by access control" "$work/monitor-fault.out" ||
  fail "fcs-fault --identity monitor: no access-control refusal: $(cat "$work/monitor-fault.out")"
# (A longer wait than the refusals need: on two loaded cores the secure endpoint handshake can
# take more than 2 s.)
"${fault_base[@]}" --timeout-s 10 --keystore "$keystore" --surface left_elevon --type stuck --angle-deg 2 \
  >"$work/operator-fault.out" 2>&1 ||
  fail "fcs-fault as operator exited $?: $(cat "$work/operator-fault.out")"
grep -q "left_elevon: acknowledged" "$work/operator-fault.out" || fail "no acknowledgement: $(cat "$work/operator-fault.out")"

# 6. Run-time parameters: only the operator's identity may set one.
param=(chrt -f "$fifo_priority" "$FCS_BIN_DIR/fcs-param" set --domain "$domain" --run secure-access --keystore "$keystore")
for who in monitor guidance; do
  rc=0
  "${param[@]}" controller.k1=4.0 --identity "$who" --timeout-s 2 >"$work/param-$who.out" 2>&1 || rc=$?
  [[ $rc -ne 0 ]] || fail "fcs-param set --identity $who was not refused"
  grep -q "refused by access control" "$work/param-$who.out" ||
    fail "fcs-param set --identity $who: no access-control refusal: $(cat "$work/param-$who.out")"
done
"${param[@]}" controller.k1=2.5 --timeout-s 10 >"$work/param-operator.out" 2>&1 ||
  fail "fcs-param set as operator exited $?: $(cat "$work/param-operator.out")"

kill -0 "$launch_pid" 2>/dev/null || fail "the run ended before the checks did (scenario too short for this machine)"
wait "$foreign_pid" || fail "the foreign-CA snapshot failed"
seen=$(cat "$work/foreign.seen")
[[ -z $seen ]] || fail "an identity from a foreign CA saw: $seen"
wait "$launch_pid" || { cat "$work/rt.err" >&2; fail "the secure realtime run failed"; }
# 4. Only the operator's command reached the bank.
applied=$(grep -c "actuator_bank: fault command .* scheduled at" "$work/rt/actuator_bank.log")
[[ $applied -eq 1 ]] || fail "the actuator bank applied $applied fault commands, expected 1 (the operator's)"
grep -q "actuator_bank: fault command .* stuck scheduled at .* on left_elevon" "$work/rt/actuator_bank.log" ||
  fail "the operator's stuck left_elevon is not the one applied"
changes=$(grep -c "controller: parameter controller.k1 = " "$work/rt/controller.log" || true)
[[ $changes -eq 1 ]] || fail "the controller applied $changes changes of controller.k1, expected 1 (the operator's)"
grep -q "controller: parameter controller.k1 = 2.5 (was 1.5)" "$work/rt/controller.log" ||
  fail "the operator's controller.k1 = 2.5 is not the one applied: $(grep "parameter controller" "$work/rt/controller.log")"

# 5. A broken signature, refused before any DDS traffic.
cp -r "$keystore" "$work/tampered"
permissions=$work/tampered/enclaves/plant/permissions.p7s
/usr/bin/python3 - "$permissions" <<'PY'
import sys
p = sys.argv[1]
data = bytearray(open(p, "rb").read())
i = data.index(b"<subject_name>") + len("<subject_name>")
data[i] ^= 0x01  # one bit of the signed text
open(p, "wb").write(bytes(data))
PY
rc=0
"$FCS_BIN_DIR/fcs-plant" --scenario "$scenario" --domain "$domain" --out "$work/x" --keystore "$work/tampered" \
  --run tampered --check >"$work/tampered.out" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || fail "a tampered permissions document: fcs-plant exited $rc, expected 2"
grep -q "$permissions" "$work/tampered.out" || fail "the refusal does not name the file: $(cat "$work/tampered.out")"
note "no credentials and a foreign CA see nothing, monitor and a service key refused (faults, parameters), operator applied; tampered permissions refused: $(tail -n 1 "$work/tampered.out")"
