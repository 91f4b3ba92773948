# shellcheck shell=bash
# Shared by the integration tests (sourced). Environment from tests/integration/CMakeLists.txt:
# FCS_SOURCE_DIR (the repository), FCS_BIN_DIR (the built binaries).
: "${FCS_SOURCE_DIR:?}" "${FCS_BIN_DIR:?}"
export FCS_BIN_DIR
launch=$FCS_SOURCE_DIR/deploy/launch.sh
source "$FCS_SOURCE_DIR/tests/harness.sh"

# fcs-monitor --once --json on DOMAIN into FILE (the run's services config), then PYTHON_CONDITION
# on its JSON as `m`: monitor_shows DOMAIN FILE PYTHON_CONDITION. For wait_until/wait_for.
monitor_shows() {
  "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$1" --services-config "${monitor_services_config:-$FCS_SOURCE_DIR/config/services.yaml}" \
    >"$2" 2>"$2.err" || return 1
  /usr/bin/python3 -c 'import json, sys
m = json.load(open(sys.argv[1]))
sys.exit(0 if eval(sys.argv[2]) else 1)' "$2" "$3"
}

# Fast DDS leaves shared-memory segments behind when a process dies; remove those no live process
# holds (fastdds shm clean only touches zombies, so tests running in parallel are safe).
clean_shm_leftovers() {
  if command -v fastdds >/dev/null 2>&1; then fastdds shm clean >/dev/null 2>&1 || true; fi
}

# A config tree in $work/config: the repository's presets, services config and QoS (symlinked)
# plus a copy of scenario NAME renamed NAME-DURATIONs with duration_s set to DURATION. Prints its path.
short_scenario() {
  local name=$1 duration_s=$2 d
  mkdir -p "$work/config/scenarios"
  for d in aircraft actuators allocators controllers fdir qos; do ln -sfn "$FCS_SOURCE_DIR/config/$d" "$work/config/$d"; done
  ln -sfn "$FCS_SOURCE_DIR/config/services.yaml" "$work/config/services.yaml"
  local out=$work/config/scenarios/$name-${duration_s}s.yaml
  sed -e "s/^duration_s: .*/duration_s: $duration_s/" -e "s/^name: .*/name: $name-${duration_s}s/" \
    "$FCS_SOURCE_DIR/config/scenarios/$name.yaml" >"$out"
  grep -q "^duration_s: $duration_s\$" "$out" || fail "could not set duration_s in $out"
  echo "$out"
}

# fdir_scenario NAME DURATION_S: short_scenario with FDIR (config/fdir/default.yaml) and a 1 deg bias
# on the left elevon from t = 1 s, which it detects at once: every FDIR topic carries samples.
fdir_scenario() {
  local base out
  base=$(short_scenario "$1" "$2")
  out=${base%.yaml}-fdir.yaml
  sed -e "s/^name: .*/name: $1-$2s-fdir/" -e "s/^reconfiguration: .*/reconfiguration: none\nfdir: default/" \
    -e "s/^faults: .*/faults: [{surface: left_elevon, type: bias, at_s: 1.0, bias_deg: 1.0}]/" "$base" >"$out"
  { grep -q "^fdir: default" "$out" && grep -q "type: bias" "$out"; } || fail "could not add fdir and a fault to $out"
  echo "$out"
}

# launch_background OUT_DIR LAUNCH_ARGS...: deploy/launch.sh --out OUT_DIR in the background (stderr to
# OUT_DIR.err), then up to 30 s for its plant to report all five services READY (the plant starts
# step 0 then). Sets launch_pid.
launch_background() {
  local out=$1
  shift
  "$launch" --out "$out" "$@" 2>"$out.err" &
  launch_pid=$!
  background_pids+=("$launch_pid")
  { wait_until 30 run_started "$out" "$launch_pid" && grep -q "all five services READY" "$out/plant.log" 2>/dev/null; } ||
    fail "the run in $out did not start: $(tail -n 3 "$out.err")"
}
# run_started OUT_DIR PID: the plant's log says all five READY, or the launcher PID is gone (both end the wait).
run_started() {
  grep -q "all five services READY" "$1/plant.log" 2>/dev/null || ! kill -0 "$2" 2>/dev/null
}

# trace_has_rows FILE N: the plant's trace.csv (written as the run goes) has more than N steps.
trace_has_rows() { [[ -f $1 && $(($(wc -l <"$1") - 1)) -gt $2 ]]; }

# fcs-sim SCENARIO OUT_DIR
run_sim() {
  "$FCS_BIN_DIR/fcs-sim" --scenario "$1" --out "$2" --quiet || fail "fcs-sim failed on $1"
}

# Byte-for-byte comparison of two runs' trace.csv and metrics.json.
assert_identical_runs() {
  local expected=$1 actual=$2 f
  for f in trace.csv metrics.json; do
    [[ -s $actual/$f ]] || fail "$actual/$f missing or empty"
    if ! cmp -s "$expected/$f" "$actual/$f"; then
      cmp "$expected/$f" "$actual/$f" | head -n 3 >&2
      diff <(head -c 100000 "$expected/$f") <(head -c 100000 "$actual/$f") | head -n 6 >&2
      fail "$f differs from fcs-sim's"
    fi
  done
}

# A number from metrics.json: json_number FILE KEY [SUBKEY] (flat "key": value lines, or one level down).
json_number() {
  /usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
for k in sys.argv[2:]:
    d = d[k]
print(d)' "$@"
}

# assert_le NAME VALUE MAX / assert_ge NAME VALUE MIN (floating point)
assert_le() { awk -v v="$2" -v m="$3" 'BEGIN { exit !(v <= m) }' || fail "$1 = $2, expected <= $3"; }
assert_ge() { awk -v v="$2" -v m="$3" 'BEGIN { exit !(v >= m) }' || fail "$1 = $2, expected >= $3"; }
