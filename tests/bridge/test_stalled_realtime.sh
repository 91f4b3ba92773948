#!/usr/bin/env bash
# Realtime loop latency (paper-deadzone, 6 s) with fcs-bridge and one Foxglove client (run A), then
# with a second client that subscribes to everything and stops reading for the whole run (run B).
# The loop keeps its latency: run B's p50 within 1.5 x run A's + 200 us (p50: the p99 of a 6-s run
# on the shared 2-core machine swings with the neighbours' load; both are reported). Both clients
# get every channel (fcs-fault publishes a fault due after the run's end, for fcs/fault_command).
# Here the bridge's DDS side competes, under the normal scheduler, with the SCHED_FIFO services and
# with whatever else runs, so neither client is required to get every sample; the lockstep test
# checks completeness and the stalled client's drop status.
# usage: test_stalled_realtime.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
scenario=$(fdir_scenario paper-deadzone 6)  # FDIR, and a fault it detects: events and diagnoses
start_bridge bridge
url=ws://127.0.0.1:$bridge_port

# run_realtime NAME stall|nostall: sets p50 and p99 (us).
run_realtime() {
  local name=$1 stall=$2
  fly_with_clients "$name" realtime "$stall" --subprotocol foxglove.sdk.v1 --allow-drops
  p50=$(json_number "$out/$name/metrics.json" loop_latency_us p50)
  p99=$(json_number "$out/$name/metrics.json" loop_latency_us p99)
  [[ -n $p50 && -n $p99 ]] || fail "run $name: no loop_latency_us in metrics.json"
}

run_realtime A nostall
p50_a=$p50 p99_a=$p99
run_realtime B stall
p50_b=$p50 p99_b=$p99
stop_bridge bridge
grep "left" "$out/bridge.log"
note "realtime loop latency: p50 ${p50_a} us, p99 ${p99_a} us with one client; p50 ${p50_b} us, p99 ${p99_b} us with a stalled client too"
assert_le "realtime p50 loop latency with the stalled client (us)" "$p50_b" "$(awk -v a="$p50_a" 'BEGIN { print 1.5 * a + 200 }')"
printf '{"p50_us_one_client": %s, "p99_us_one_client": %s, "p50_us_with_stalled_client": %s, "p99_us_with_stalled_client": %s}\n' \
  "$p50_a" "$p99_a" "$p50_b" "$p99_b" >"$out/timing.json"
note "the loop kept its latency with a stalled client"
