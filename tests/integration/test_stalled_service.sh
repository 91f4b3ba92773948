#!/usr/bin/env bash
# A service that stops answering in lockstep (the controller frozen with SIGSTOP) ends the run, and
# the plant and the launcher name it (the launcher blames the frozen controller, not the plant):
#   stall:  lockstep_step_timeout_ms set below the liveliness lease -> the plant exits 3, "lockstep
#           stalled at step k: waited ... for fcs/virtual_command (from controller), ..."
#   silent: the shipped config (5 s step timeout, 2 s lease) -> the controller's service_status
#           liveliness lapses first; the plant exits 4 naming it and what step k waited for.
# usage: test_stalled_service.sh stall|silent DOMAIN
source "$(dirname "$0")/lib.sh"
kind=$1 domain=$2
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 20)
if [[ $kind == stall ]]; then
  rm "$work/config/services.yaml"
  sed 's/^lockstep_step_timeout_ms: [0-9]*/lockstep_step_timeout_ms: 500/' "$FCS_SOURCE_DIR/config/services.yaml" \
    >"$work/config/services.yaml"
  grep -q "^lockstep_step_timeout_ms: 500 " "$work/config/services.yaml" || fail "could not set the step timeout"
fi
"$launch" --scenario "$scenario" --domain "$domain" --out "$work/dds" 2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")
# Freeze the controller once the loop flies (500 steps in the trace).
wait_for 30 "the run flying 500 steps" trace_has_rows "$work/dds/trace.csv" 500
kill -STOP "$(cat "$work/dds/controller.pid")"
wait "$launch_pid"
rc=$?
cat "$work/launch.err"
plant_log=$work/dds/plant.log
if [[ $kind == stall ]]; then
  [[ $rc -eq 3 ]] || fail "launch.sh exited $rc, expected 3 (stalled)"
  grep -qE "lockstep stalled at step [0-9]+: waited 500 ms for fcs/virtual_command \(from controller\)" "$plant_log" ||
    fail "the plant did not report the stall naming the step and the controller"
  # The frozen controller is blamed, not the plant that reported the stall.
  grep -qE "launch: failed: controller \(frozen, then stopped by the launcher\): .*plant \(exit 3\): (plant: )?lockstep stalled at step" \
    "$work/launch.err" || fail "the launcher did not blame the frozen controller for the stall"
else
  [[ $rc -eq 1 ]] || fail "launch.sh exited $rc, expected 1"
  grep -qE "controller went silent \(service_status liveliness lost\) at step [0-9]+, which was waiting for fcs/virtual_command \(from controller\)" \
    "$plant_log" || fail "the plant did not name the silent controller and the step"
  grep -qE "launch: failed: controller \(frozen, then stopped by the launcher\): .*plant \(exit 4\): .*controller went silent" \
    "$work/launch.err" || fail "the launcher did not blame the frozen controller"
fi
note "$kind detected and named"
