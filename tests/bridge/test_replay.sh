#!/usr/bin/env bash
# fcs-bridge against fcs-replay of a recording: a lockstep run of paper-deadzone (5 s) recorded with
# fcs-record (deploy/launch.sh --record, domain DOMAIN), then replayed on DOMAIN + 1 at twice the
# recorded speed with fcs-bridge and a Foxglove client there: every channel arrives and the decoded
# loop topics equal the recorded run's trace.csv step for step (js/check-live.js).
# usage: test_replay.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
scenario=$(fdir_scenario paper-deadzone 5)  # FDIR, and a fault it detects: events and diagnoses
# A fault command in the recording too (due after the run's end, so the run is not changed).
"$FCS_BIN_DIR/fcs-fault" inject --domain "$domain" --scenario "$scenario" --surface right_amt --type float \
  --at-s 1000 --timeout-s 30 >"$out/fault.log" 2>&1 &
fault=$!
background_pids+=("$fault")
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$out/run" --record "$out/run.mcap" \
  2>"$out/run-launch.log" || fail "the recorded run failed: $(tail -3 "$out/run-launch.log")"
wait "$fault" || fail "fcs-fault inject exited non-zero: $(cat "$out/fault.log")"
note "recorded $(grep -o 'recorded .*' "$out/run-launch.log")"

domain=$((domain + 1))
start_bridge bridge
node_bg client check-live.js --url "ws://127.0.0.1:$bridge_port" --subprotocol foxglove.websocket.v1 \
  --ready "$out/client.ready" --done "$out/client.done" --trace "$out/run/trace.csv" --max-first-step 2000 \
  --summary "$out/client.json"
client=$node_pid
wait_for_file "$out/client.ready" 20 "$client" || fail "the client did not subscribe: $(cat "$out/client.log")"
"$FCS_BIN_DIR/fcs-replay" "$out/run.mcap" --domain "$domain" --rate 2 -q >"$out/replay.log" 2>&1 ||
  fail "fcs-replay failed: $(tail -3 "$out/replay.log")"
cat "$out/replay.log"
touch "$out/client.done"
rc=0
wait "$client" || rc=$?
cat "$out/client.log"
[[ $rc -eq 0 ]] || fail "the client's checks failed on the replay"
stop_bridge bridge
note "the replayed recording reaches Foxglove clients as the live run did: trace.csv step for step"
