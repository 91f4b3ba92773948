#!/usr/bin/env bash
# A Cyclone DDS reader of every FCS topic during a lockstep run of the five Fast DDS services
# (docs/INTEROP.md). It joins as the recorder the services wait for (participant name fcs-record,
# deploy/launch.sh --await-recorder) and starts before the services: a Cyclone VOLATILE reader that
# matches a Fast DDS writer after the writer matched it starts at its next sample (docs/INTEROP.md),
# so both sides must have matched before step 0. Asserted:
#   1. Cyclone accepted every Fast DDS endpoint (no rejected discovery data or QoS on its stderr);
#   2. every step of every loop topic arrived once, and the values Cyclone decoded are trace.csv's,
#      exactly (check_observed.py); every service's FINISHED status and every surface's health too;
#   3. the run with the Cyclone reader is still fcs-sim's, byte for byte;
#   4. fcs-monitor, in the same run, still sees the five services.
# usage: test_cyclone_reader.sh SCENARIO_NAME DOMAIN
source "$(dirname "$0")/lib.sh"
scenario_name=$1 domain=$2
clean_shm_leftovers
scenario=$FCS_SOURCE_DIR/config/scenarios/$scenario_name.yaml
run_sim "$scenario" "$work/sim"

mkdir -p "$work/cyclone"
"$FCS_BIN_DIR/fcs-cyclone-observer" --domain "$domain" --out "$work/cyclone" --name fcs-record --timeout-s 100 \
  >"$work/observer.out" 2>"$work/observer.err" &
observer_pid=$!
background_pids+=("$observer_pid")
wait_for_line "$work/observer.out" "^observing"

start=$SECONDS
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --await-recorder \
  2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")
for _ in $(seq 1 300); do
  grep -q "all five services READY" "$work/dds/plant.log" 2>/dev/null && break
  sleep 0.1
done
"$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" >"$work/monitor.json" 2>"$work/monitor.err" ||
  fail "fcs-monitor exited $?: $(cat "$work/monitor.err")"
wait "$launch_pid" || { cat "$work/launch.err" >&2; fail "launch.sh exited non-zero (logs in $work/dds)"; }
note "lockstep run took $((SECONDS - start)) s wall"
wait_after_run "$observer_pid" observer
cat "$work/observer.out"

assert_cyclone_accepted_everything "$work/observer.err"
/usr/bin/python3 "$(dirname "$0")/check_observed.py" "$work/cyclone" "$work/dds/trace.csv" ||
  fail "what Cyclone decoded is not the run's trace.csv"
assert_identical_runs "$work/sim" "$work/dds"
note "trace.csv and metrics.json identical to fcs-sim's with the Cyclone reader on the bus"
/usr/bin/python3 - "$work/monitor.json" <<'PY' ||
import json, sys
snapshot = json.load(open(sys.argv[1]))
services = snapshot["services"]
missing = [n for n in ("plant", "guidance", "controller", "allocator", "actuator_bank")
           if not services.get(n, {}).get("alive")]
sys.exit(1 if missing else 0)
PY
  fail "fcs-monitor did not see the five services alive: $(cat "$work/monitor.json")"
note "fcs-monitor saw the five services alive during the run"
