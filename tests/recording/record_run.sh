#!/usr/bin/env bash
# Records the lockstep paper run (paper-none) through deploy/launch.sh with fcs-record, then checks
# the file the way issue 5 asks.
#   record_run.sh paper   BIN_DIR JS_DIR WORK_DIR DOMAIN
#     SIGINT after the run: the official TypeScript reader (@mcap/core) opens the file indexed, the
#     CRCs match, one channel per topic, every loop topic has one message per step and none was
#     lost (recorded + reported as missed before matching = published: the plant does not wait
#     for the recorder, so a late match can cost the first steps), the payloads decoded with the
#     recorded IDL equal trace.csv; fcs-export reproduces trace.csv byte for byte (from the first
#     recorded step) and, when every step was recorded, metrics.json's values.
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
  [[ -n $launcher ]] && kill -TERM "$launcher" 2>/dev/null || true
}
trap cleanup EXIT
for _ in $(seq 100); do
  grep -q "fcs-record: recording" "$work/record.log" && break
  sleep 0.1
done
grep -q "fcs-record: recording" "$work/record.log" || fail "fcs-record did not start: $(cat "$work/record.log")"

# The plant starts step 0 as soon as the five services are READY; it does not wait for the
# recorder. Starting the plant first (and the others after it, 300 ms apart) gives the recorder
# the whole start-up to match the plant's writers; every other writer's first sample waits for
# its service's READY to reach the plant.
FCS_BIN_DIR=$bin "$repo/deploy/launch.sh" --scenario "$scenario" --domain "$domain" --out "$work/run" \
  --order plant,actuator_bank,allocator,controller,guidance --start-gap-ms 300 >"$work/launch.log" 2>&1 &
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
  # The recovered rows are the plant's rows of the same steps, byte for byte (from the first step
  # every publisher had matched: the plant does not wait for the recorder).
  first=$(sed -n 2p "$work/export/trace.csv" | cut -d, -f1)
  { head -1 "$work/run/trace.csv"; sed -n "$((first + 2)),$((first + rows + 1))p" "$work/run/trace.csv"; } |
    cmp - "$work/export/trace.csv" || fail "the recovered trace differs from the plant's steps $first.."
  echo "sigkill: steps $first..$((first + rows - 1)) recovered, equal to the plant's trace.csv"
  exit 0
fi

wait "$launcher" || fail "the run failed: $(tail -5 "$work/launch.log")"
launcher=""
kill -INT "$recorder"
wait "$recorder" || fail "fcs-record exited $?: $(cat "$work/record.log")"
cat "$work/record.log"

node "$js/check-mcap.js" "$work/run.mcap" --trace "$work/run/trace.csv"

# Every published loop sample is accounted for: none lost mid-run, and recorded + missed before
# matching (the plant does not wait for the recorder) = the 20000 steps.

python3 - "$work/stats.json" "$work/missed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
loop = ["fcs/aircraft_state", "fcs/reference", "fcs/virtual_command", "fcs/surface_command", "fcs/surface_state"]
bad = [f"{t}: lost {v['lost']}, rejected {v['rejected']}, gaps {v['sequence_gaps']}"
       for t, v in s["topics"].items() if t in loop and (v["lost"] or v["rejected"] or v["sequence_gaps"])]
bad += [f"{t}: {v['messages']} recorded + {v['missed_at_start']} missed before matching != 20000 published"
        for t, v in s["topics"].items() if t in loop and v["messages"] + v["missed_at_start"] != 20000]
if bad:
    sys.exit("FAIL: " + "; ".join(bad))
missed = max(s["topics"][t]["missed_at_start"] for t in loop)
open(sys.argv[2], "w").write(str(missed))
PY

"$bin/fcs-export" "$work/run.mcap" --out "$work/export" --scenario "$scenario" || fail "fcs-export failed"
missed=$(cat "$work/missed")
if ((missed == 0)); then
  cmp "$work/run/trace.csv" "$work/export/trace.csv" || fail "exported trace.csv differs from the plant's"
else
  # The steps before the last publisher matched are not in the recording: the exported rows must
  # be the plant's rows of the steps after them, byte for byte.
  echo "note: the recorder matched a publisher $missed steps late (the plant does not wait for it)"
  { head -1 "$work/run/trace.csv"; tail -n +$((missed + 2)) "$work/run/trace.csv"; } | cmp - "$work/export/trace.csv" ||
    fail "exported trace.csv differs from the plant's steps $missed.."
fi
((missed > 0)) || python3 - "$work/run/metrics.json" "$work/export/metrics.json" <<'PY'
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
