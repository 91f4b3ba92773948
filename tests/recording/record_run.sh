#!/usr/bin/env bash
# Records the lockstep paper run (paper-none) through deploy/launch.sh with fcs-record, then checks
# the file, per case:
#   record_run.sh paper   BIN_DIR JS_DIR WORK_DIR DOMAIN
#     SIGINT after the run: the official TypeScript reader (@mcap/core) opens the file indexed, the
#     CRCs match, one channel per topic, every loop topic has one message per step from step 0
#     and none was lost or missed (the services wait for the recorder: --await-recorder), the
#     payloads decoded with the recorded IDL equal trace.csv; fcs-export reproduces trace.csv byte
#     for byte and metrics.json's values.
#   record_run.sh replay  BIN_DIR JS_DIR WORK_DIR DOMAIN
#     fcs-replay of that recording into a live fcs-allocator (on DOMAIN + 1; fcs-replay stands in for
#     the other four services) reproduces the recorded surface_command of every step (--compare),
#     and the allocator finishes with the replayed plant; an allocator with other weights is caught
#     (exit 4, steps that differ); a truncated copy replays its prefix and exits 3 naming the
#     damage; a file that is not MCAP exits 1.
#   record_run.sh sigkill BIN_DIR JS_DIR WORK_DIR DOMAIN
#     SIGKILL mid-run: fcs-export reads the prefix (exit 3, "not closed"), and its trace.csv holds
#     at least 2000 steps, equal to the plant's rows of the same steps.
set -euo pipefail
case_name=$1 bin=$2 js=$3 work=$4 domain=$5
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
scenario=$repo/config/scenarios/paper-none.yaml

rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

"$bin/fcs-record" -o "$work/run.mcap" --domain "$domain" --stats-json "$work/stats.json" -q >"$work/record.log" 2>&1 &
recorder=$!
launcher=""
cleanup() {
  kill -KILL "$recorder" 2>/dev/null || true
  if [[ -n $launcher ]]; then kill -TERM "$launcher" 2>/dev/null || true; fi
}
trap cleanup EXIT
for _ in $(seq 100); do
  grep -q "fcs-record: recording" "$work/record.log" && break
  sleep 0.1
done
grep -q "fcs-record: recording" "$work/record.log" || fail "fcs-record did not start: $(cat "$work/record.log")"

# --await-recorder: every service waits for the recorder's readers before READY, so the recording
# holds the run from step 0.
FCS_BIN_DIR=$bin "$repo/deploy/launch.sh" --scenario "$scenario" --domain "$domain" --out "$work/run" \
  --await-recorder >"$work/launch.log" 2>&1 &
launcher=$!

if [[ $case_name == sigkill ]]; then
  # Kill the recorder once it has written a few seconds of the run (1-s chunks).
  for _ in $(seq 300); do
    size=$(stat -c %s "$work/run.mcap" 2>/dev/null || echo 0)
    ((size > 1500000)) && break
    sleep 0.1
  done
  kill -KILL "$recorder"
  wait "$recorder" 2>/dev/null || true
  wait "$launcher" || fail "the run failed: $(tail -5 "$work/launch.log")"
  launcher=""
  set +e
  "$bin/fcs-export" "$work/run.mcap" --out "$work/export" >"$work/export.log" 2>&1
  rc=$?
  set -e
  cat "$work/export.log"
  ((rc == 3)) || fail "fcs-export of the killed recording exited $rc, expected 3 (damaged, exported)"
  grep -q "without a Data End record: the file was not closed" "$work/export.log" || fail "no 'not closed' report"
  rows=$(($(wc -l <"$work/export/trace.csv") - 1))
  ((rows >= 2000)) || fail "only $rows steps recovered from the killed recording"
  # The recovered rows are the plant's first rows, byte for byte (the services waited for the
  # recorder, so the recording starts at step 0).
  first=$(sed -n 2p "$work/export/trace.csv" | cut -d, -f1)
  [[ $first == 0 ]] || fail "the recovered trace starts at step $first, not 0"
  head -n $((rows + 1)) "$work/run/trace.csv" | cmp - "$work/export/trace.csv" ||
    fail "the recovered trace differs from the plant's steps 0..$((rows - 1))"
  echo "sigkill: steps 0..$((rows - 1)) recovered, equal to the plant's trace.csv"
  exit 0
fi

wait "$launcher" || fail "the run failed: $(tail -5 "$work/launch.log")"
launcher=""
kill -INT "$recorder"
wait "$recorder" || fail "fcs-record exited $?: $(cat "$work/record.log")"
cat "$work/record.log"

if [[ $case_name == replay ]]; then
  replay_domain=$((domain + 1))
  allocator=""
  # shellcheck disable=SC2317 # run by the EXIT trap
  cleanup() {
    kill -KILL "$recorder" 2>/dev/null || true
    if [[ -n $allocator ]]; then kill -KILL "$allocator" 2>/dev/null || true; fi
  }
  # run_replay SCENARIO NAME REPLAY_ARGS...: a live allocator on SCENARIO against the recording;
  # sets replay_rc and allocator_rc.
  run_replay() {
    local scen=$1 name=$2
    shift 2
    "$bin/fcs-allocator" --scenario "$scen" --domain "$replay_domain" >"$work/$name-allocator.log" 2>&1 &
    allocator=$!
    set +e
    "$bin/fcs-replay" "$work/run.mcap" --domain "$replay_domain" --live allocator -q "$@" >"$work/$name.log" 2>&1
    replay_rc=$?
    wait "$allocator"
    allocator_rc=$?
    set -e
    allocator=""
    cat "$work/$name.log"
  }
  run_replay "$scenario" replay --compare --rate 4
  ((replay_rc == 0)) || fail "fcs-replay --compare exited $replay_rc"
  grep -q "compare fcs/surface_command: 20000 recorded outputs of the replayed steps, 20000 received, 20000 equal, 0 differ, 0 missing" \
    "$work/replay.log" || fail "the live allocator's outputs are not the recorded ones"
  ((allocator_rc == 0)) || fail "the live allocator exited $allocator_rc: $(tail -3 "$work/replay-allocator.log")"
  grep -q "allocator exits 0: state FINISHED" "$work/replay-allocator.log" || fail "the allocator did not finish with the replayed plant"
  grep -q "rejected 0 " "$work/replay-allocator.log" || fail "the live allocator rejected replayed samples: $(tail -1 "$work/replay-allocator.log")"

  # The comparison can fail: an allocator with other weights answers differently.
  cp -r "$repo/config" "$work/config"
  sed -i 's/^weights_B: .*/weights_B: [1.0, 1.0, 2.0, 1.0, 1.0]/' "$work/config/allocators/pseudo_inverse.yaml"
  run_replay "$work/config/scenarios/paper-none.yaml" replay-other --compare --rate 4
  ((replay_rc == 4)) || fail "fcs-replay --compare against a different allocator exited $replay_rc, expected 4"
  grep -Eq "compare fcs/surface_command: 20000 recorded outputs .* [1-9][0-9]* differ.*first difference at step" \
    "$work/replay-other.log" || fail "the differing outputs were not reported"

  # Damage: a truncated copy replays up to the damage and says where it is; not MCAP at all exits 1.
  head -c 3000000 "$work/run.mcap" >"$work/truncated.mcap"
  set +e
  "$bin/fcs-replay" "$work/truncated.mcap" --domain "$replay_domain" --rate 50 -q >"$work/truncated.log" 2>&1
  rc=$?
  set -e
  cat "$work/truncated.log"
  ((rc == 3)) || fail "fcs-replay of a truncated file exited $rc, expected 3"
  grep -q "truncated.mcap: truncated at byte" "$work/truncated.log" || fail "the truncation was not reported"
  grep -q "replayed everything before the damage" "$work/truncated.log" || fail "no prefix replay reported"
  replayed=$(awk '/samples replayed in/ { print $2 }' "$work/truncated.log")
  ((replayed > 10000)) || fail "only $replayed samples replayed from the truncated file's prefix"
  echo "not an mcap file" >"$work/bogus.mcap"
  set +e
  "$bin/fcs-replay" "$work/bogus.mcap" --domain "$replay_domain" >"$work/bogus.log" 2>&1
  rc=$?
  set -e
  { ((rc == 1)) && grep -q "not an MCAP file" "$work/bogus.log"; } || fail "not-MCAP: exit $rc, $(cat "$work/bogus.log")"
  echo "replay: the live allocator reproduced all 20000 recorded surface commands; damage and differences reported"
  exit 0
fi

node "$js/check-mcap.js" "$work/run.mcap" --trace "$work/run/trace.csv"

# Every published loop sample was recorded: none lost, none missed before matching (the services
# waited for the recorder), 20000 per loop topic.
python3 - "$work/stats.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
loop = ["fcs/aircraft_state", "fcs/reference", "fcs/virtual_command", "fcs/surface_command", "fcs/surface_state"]
bad = [f"{t}: lost {v['lost']}, rejected {v['rejected']}, gaps {v['sequence_gaps']}, missed before matching "
       f"{v['missed_at_start']}, recorded {v['messages']} of 20000"
       for t, v in s["topics"].items()
       if t in loop and (v["lost"] or v["rejected"] or v["sequence_gaps"] or v["missed_at_start"] or v["messages"] != 20000)]
if bad:
    sys.exit("FAIL: " + "; ".join(bad))
PY

"$bin/fcs-export" "$work/run.mcap" --out "$work/export" --scenario "$scenario" || fail "fcs-export failed"
cmp "$work/run/trace.csv" "$work/export/trace.csv" || fail "exported trace.csv differs from the plant's"
python3 - "$work/run/metrics.json" "$work/export/metrics.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
a.pop("loop_latency_us", None)
b.pop("recorded_loop_latency_us", None)
if a != b:
    sys.exit(f"FAIL: exported metrics differ:\n{a}\n{b}")
PY
for t in aircraft_state reference virtual_command surface_command surface_state surface_health fault_command service_status; do
  [[ -f $work/export/$t.csv ]] || fail "fcs-export wrote no $t.csv"
done
echo "paper: recorded, checked by @mcap/core, equal to trace.csv; export round-trips trace.csv and metrics.json"
