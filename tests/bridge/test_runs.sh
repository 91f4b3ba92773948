#!/usr/bin/env bash
# fcs-bridge across runs (docs/BRIDGE.md):
#   1. a run with FDIR, then one without (lockstep, 2 s each): a client that connects afterwards gets
#      the five services of the second run, FINISHED, and no fcs-fdir; a client attached through
#      both is told of the new run (status fcs-bridge.run);
#   2. five realtime runs (1 s each) with two clients attached: each client's last fcs/service_status
#      of each of the five services is FINISHED, or the bridge told that client why not (a stall,
#      loop steps missing on the bus, messages dropped).
# usage: test_runs.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
start_bridge bridge
url=ws://127.0.0.1:$bridge_port

# client NAME DONE_FILE [check-live args...]: a check-live client, until DONE_FILE exists; sets node_pid.
# subscribed NAME PID: waits until it has subscribed.
client() {
  local name=$1 done=$2
  shift 2
  node_bg "$name" check-live.js --url "$url" --subprotocol foxglove.sdk.v1 --ready "$out/$name.ready" \
    --done "$done" --allow-drops --any-channels --summary "$out/$name.json" "$@"
}
subscribed() {
  wait_for_file "$out/$1.ready" 20 "$2" || fail "client $1 did not subscribe: $(cat "$out/$1.log")"
}
summary() {  # NAME EXPRESSION: a Python expression over the client's summary d
  /usr/bin/python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print($2)" "$out/$1.json"
}

# ---- 1. FDIR, then plain
client through "$out/through.done"
through=$node_pid
subscribed through "$through"
fdir=$(fdir_scenario paper-deadzone 2)  # its fault at 1 s
# 2 s, not 1: the services do not wait for the bridge (docs/BRIDGE.md), and a 1 s lockstep run's plant
# lives 0.8 s, on a loaded machine less than the bridge may take to discover and match it.
plain=$(short_scenario paper-deadzone 2)
"$launch" --scenario "$fdir" --domain "$domain" --out "$out/fdir" 2>"$out/fdir.err" || fail "the FDIR run failed: $(tail -n 3 "$out/fdir.err")"
grep -q "fdir exited 0" "$out/fdir.err" || fail "the FDIR run had no fcs-fdir: $(cat "$out/fdir.err")"
"$launch" --scenario "$plain" --domain "$domain" --out "$out/plain" 2>"$out/plain.err" || fail "the plain run failed: $(tail -n 3 "$out/plain.err")"
touch "$out/late.done"
client late "$out/late.done" --final-statuses 5
subscribed late "$node_pid"
rc=0
wait "$node_pid" || rc=$?
[[ $rc -eq 0 ]] || fail "the late client: $(cat "$out/late.log")"
[[ $(summary late 'd["finished"]') == "['actuator_bank', 'allocator', 'controller', 'guidance', 'plant']" ]] ||
  fail "the late client got $(summary late 'd["finished"]'), expected the plain run's five services"
touch "$out/through.done"
wait "$through"
summary through '"\n".join(d["statuses"])' | grep -q "^fcs-bridge: run .* on the bus; the ended run(s) .* forgotten$" ||
  fail "the client attached through both runs was not told of the new run: $(summary through 'd["statuses"]')"
note "after an FDIR run and a plain one, a late client gets the plain run's five services; an attached client was told"

# ---- 2. five realtime runs, two clients each
realtime=$(short_scenario paper-deadzone 1)
explained=0
for r in $(seq 1 5); do
  client "a$r" "$out/run$r.done" --final-statuses 5
  a=$node_pid
  client "b$r" "$out/run$r.done" --final-statuses 5
  b=$node_pid
  subscribed "a$r" "$a"
  subscribed "b$r" "$b"
  "$launch" --scenario "$realtime" --mode realtime --domain "$domain" --out "$out/run$r" 2>"$out/run$r.err" ||
    fail "realtime run $r failed: $(tail -n 3 "$out/run$r.err")"
  touch "$out/run$r.done"
  for c in "a$r:$a" "b$r:$b"; do
    rc=0
    wait "${c#*:}" || rc=$?
    [[ $rc -eq 0 ]] || fail "run $r, client ${c%%:*}: $(cat "$out/${c%%:*}.log")"
    if [[ $(summary "${c%%:*}" 'len(d["finished"] or [])') -ne 5 ]]; then
      explained=$((explained + 1))
      note "run $r, client ${c%%:*}: not every final status; the bridge said: $(summary "${c%%:*}" 'd["explained"]')"
    fi
  done
done
stop_bridge bridge
grep "stopped;" "$out/bridge.log"
note "five realtime runs, two clients each: every final status delivered, or the bridge said why not ($explained times)"
