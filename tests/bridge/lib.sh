# shellcheck shell=bash
# Shared by the bridge's end-to-end tests (sourced): SCRIPT OUT_DIR DOMAIN. Builds on
# tests/integration/lib.sh (short_scenario, json_number, fail, the cleanup of background_pids);
# everything a test wants kept (logs, runs, screenshots) goes to OUT_DIR, in the build tree.
# Environment from tests/bridge/CMakeLists.txt: FCS_SOURCE_DIR, FCS_BIN_DIR, FCS_BRIDGE_JS_DIR, FCS_NODE.
: "${FCS_BRIDGE_JS_DIR:?}" "${FCS_NODE:?}"
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
out=$1
domain=$2
rm -rf "$out"
mkdir -p "$out"
clean_shm_leftovers

# start_bridge NAME [fcs-bridge args...]: on $domain, any free port; sets bridge_pid and bridge_port.
start_bridge() {
  local name=$1
  shift
  "$FCS_BIN_DIR/fcs-bridge" --domain "$domain" --port 0 --bridge-config "$FCS_SOURCE_DIR/config/bridge.yaml" "$@" \
    >"$out/$name.log" 2>&1 &
  bridge_pid=$!
  background_pids+=("$bridge_pid")
  local _
  for _ in $(seq 100); do
    grep -q "fcs-bridge: serving" "$out/$name.log" && break
    kill -0 "$bridge_pid" 2>/dev/null || fail "fcs-bridge exited: $(cat "$out/$name.log")"
    sleep 0.1
  done
  bridge_port=$(grep -o 'serving ws://[0-9.]*:[0-9]*' "$out/$name.log" | sed 's/.*://')
  [[ -n $bridge_port ]] || fail "fcs-bridge did not start: $(cat "$out/$name.log")"
}

# stop_bridge NAME: SIGTERM; it must exit 0.
stop_bridge() {
  kill -TERM "$bridge_pid"
  local rc=0
  wait "$bridge_pid" || rc=$?
  [[ $rc -eq 0 ]] || fail "fcs-bridge exited $rc on SIGTERM: $(tail -3 "$out/$1.log")"
}

# wait_for_file FILE SECONDS PID: the file appears while PID runs.
wait_for_file() {
  local file=$1 seconds=$2 pid=$3 _
  for _ in $(seq $((seconds * 10))); do
    [[ -e $file ]] && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}

# node_bg NAME SCRIPT args...: a node client in the background (log $out/NAME.log); sets node_pid.
node_bg() {
  local name=$1 script=$2
  shift 2
  FCS_SOURCE_DIR=$FCS_SOURCE_DIR "$FCS_NODE" "$FCS_BRIDGE_JS_DIR/$script" "$@" >"$out/$name.log" 2>&1 &
  node_pid=$!
  background_pids+=("$node_pid")
}

# The plant's wall time of the run (step 0 to the last step), from its summary line.
plant_wall_s() {
  sed -n 's/.* s sim) in \([0-9.]*\) s wall.*/\1/p' "$1/plant.log" | tail -n 1
}

# fly_with_clients NAME MODE stall|nostall [--require-drops] CHECK_LIVE_ARGS...: one run of
# $scenario under launch.sh (MODE, into $out/NAME) watched through $url by a check-live.js client
# (CHECK_LIVE_ARGS) and, with stall, by a second client that subscribes to everything and stops
# reading (--require-drops: it must be told it lost messages). fcs-fault publishes a fault due after
# the run's end, so fcs/fault_command carries a sample without changing the run.
# shellcheck disable=SC2154 # url and scenario are the calling test's
fly_with_clients() {
  local name=$1 mode=$2 stall=$3 checker stalled="" rc=0 stall_args=()
  shift 3
  if [[ ${1:-} == --require-drops ]]; then
    stall_args+=(--require-drops)
    shift
  fi
  node_bg "$name-client" check-live.js --url "$url" --ready "$out/$name.ready" --done "$out/$name.done" \
    --summary "$out/$name-client.json" "$@"
  checker=$node_pid
  wait_for_file "$out/$name.ready" 20 "$checker" || fail "the client did not subscribe: $(cat "$out/$name-client.log")"
  if [[ $stall == stall ]]; then
    node_bg "$name-stalled" stall-client.js --url "$url" --subprotocol foxglove.websocket.v1 \
      --ready "$out/$name.stalled" --done "$out/$name.done" --summary "$out/$name-stalled.json" "${stall_args[@]}"
    stalled=$node_pid
    wait_for_file "$out/$name.stalled" 20 "$stalled" || fail "the stalled client did not start: $(cat "$out/$name-stalled.log")"
  fi
  "$FCS_BIN_DIR/fcs-fault" inject --domain "$domain" --scenario "$scenario" --surface right_amt --type float \
    --at-s 1000 --timeout-s 30 >"$out/$name-fault.log" 2>&1 &
  local fault=$!
  background_pids+=("$fault")
  "$launch" --scenario "$scenario" --mode "$mode" --domain "$domain" --out "$out/$name" 2>"$out/$name-launch.log" ||
    fail "run $name failed: $(tail -3 "$out/$name-launch.log")"
  wait "$fault" || fail "fcs-fault inject exited non-zero: $(cat "$out/$name-fault.log")"
  touch "$out/$name.done"
  wait "$checker" || rc=$?
  cat "$out/$name-client.log"
  [[ $rc -eq 0 ]] || fail "run $name: the client's checks failed"
  if [[ -n $stalled ]]; then
    rc=0
    wait "$stalled" || rc=$?
    cat "$out/$name-stalled.log"
    [[ $rc -eq 0 ]] || fail "run $name: the stalled client's checks failed (with --require-drops: it was not told it lost messages)"
  fi
}
