# shellcheck shell=bash
# Shared by the interop tests (sourced): tests/integration/lib.sh (work dir, cleanup, fail, fcs-sim,
# run comparison) plus Cyclone DDS configured for the FCS bus.
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
export CYCLONEDDS_URI=file://$FCS_SOURCE_DIR/config/interop/cyclonedds.xml
# The run the Cyclone programs join (its partition, fcs.run.ID) and deploy/launch.sh names its run.
export FCS_RUN=cyclone-$$

# wait_for_line FILE PATTERN: up to 10 s for a line of a background program's output.
wait_for_line() {
  local _
  for _ in $(seq 1 100); do
    grep -q "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  fail "no '$2' in $1: $(cat "$1" "${1%.out}.err" 2>/dev/null)"
}

# wait_after_run PID NAME: once the services have exited, a Cyclone program has its last sample or
# never will: up to 10 s for it to exit, then it is stopped and the test fails.
wait_after_run() {
  local pid=$1 name=$2 _
  for _ in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    wait "$pid"
    fail "$name still waiting 10 s after the services exited: $(tail -n 5 "$work/$name.err")"
  fi
  wait "$pid" || fail "$name exited $?: $(tail -n 5 "$work/$name.err")"
}

# Cyclone reports a discovery message it rejects (an endpoint it drops) as a warning on stderr.
assert_cyclone_accepted_everything() {
  local log=$1
  if grep -E -i "invalid|malformed|incompatible" "$log" >&2; then
    fail "Cyclone DDS rejected discovery data or QoS of the FCS participants (above, from $log)"
  fi
}
