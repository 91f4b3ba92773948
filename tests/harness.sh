# shellcheck shell=bash disable=SC2034 # the variables are for the tests that source this
# The frame of every shell test, sourced first by tests/*/lib.sh: the test's name and work
# directory (kept when it fails), the background processes it started (stopped on exit, with
# $harness_kill_signal, default TERM), cleanup_steps (functions run on exit after them), and the
# verdicts fail, note and skip (exit 77). harness_tag names the work directory's kind.
set -uo pipefail

test_name=$(basename "$0" .sh)
work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_${harness_tag:-it}_${test_name}_XXXXXX")
background_pids=()
cleanup_steps=()

cleanup() {
  local p step
  for p in "${background_pids[@]+"${background_pids[@]}"}"; do kill "-${harness_kill_signal:-TERM}" "$p" 2>/dev/null; done
  wait 2>/dev/null
  for step in "${cleanup_steps[@]+"${cleanup_steps[@]}"}"; do "$step"; done
  if [[ ${keep_work:-0} -eq 0 ]]; then rm -rf "$work"; fi
}
trap cleanup EXIT

fail() {
  echo "FAIL ($test_name): $*" >&2
  keep_work=1
  echo "kept $work" >&2
  exit 1
}
note() { echo "$test_name: $*"; }
# The services' SCHED_FIFO priority (realtime_fifo_priority of config/services.yaml): the tools that
# must keep up beside realtime loops run at it (chrt -f "$fifo_priority"), as docs/USAGE.md says.
fifo_priority=$(sed -n 's/^realtime_fifo_priority: *\([0-9]*\).*/\1/p' "$FCS_SOURCE_DIR/config/services.yaml")
[[ -n $fifo_priority ]] || { echo "harness: no realtime_fifo_priority in $FCS_SOURCE_DIR/config/services.yaml" >&2; exit 1; }
skip() {
  echo "SKIP ($test_name): $*"
  exit 77
}

# wait_until SECONDS COMMAND...: runs COMMAND every 0.1 s until it succeeds (status 0) or SECONDS
# (whole seconds) have passed (status 1). Nothing in the tests waits a fixed time for something:
# they wait for the state they need, with a bound.
wait_until() {
  local seconds=$1 deadline
  shift
  deadline=$((${EPOCHREALTIME/./} + seconds * 1000000))
  until "$@"; do
    ((${EPOCHREALTIME/./} < deadline)) || return 1
    sleep 0.1
  done
}
# wait_for SECONDS WHAT COMMAND...: wait_until, failing the test with "WHAT: not within SECONDS s".
wait_for() {
  local seconds=$1 what=$2
  shift 2
  wait_until "$seconds" "$@" || fail "$what: not within $seconds s"
}
