#!/usr/bin/env bash
# Records the lockstep paper run (paper-none) through deploy/launch.sh with fcs-record, then checks
# the file, per case:
#   record_run.sh paper   BIN_DIR JS_DIR WORK_DIR DOMAIN
#     deploy/launch.sh --record: the official TypeScript reader (@mcap/core) opens the file indexed,
#     the CRCs match, one channel per topic, every loop topic has one message per step from step 0
#     and none was lost or missed (the services wait for the recorder), the payloads decoded with
#     the recorded IDL equal trace.csv; the run manifest read by @mcap/core holds the run's id and
#     mode and exactly the config files of the run, byte for byte; fcs-export without --scenario
#     (the manifest's, in a temporary directory it removes) reproduces trace.csv byte for byte and
#     metrics.json's values, and --scenario still overrides the manifest.
#   record_run.sh replay  BIN_DIR JS_DIR WORK_DIR DOMAIN
#     fcs-replay of that recording into a live fcs-allocator (on DOMAIN + 1; fcs-replay stands in for
#     the other four services) reproduces the recorded surface_command of every step (--compare),
#     and the allocator finishes with the replayed plant; an allocator with other weights is caught
#     (exit 4, steps that differ); a truncated copy replays its prefix and exits 3 naming the
#     damage; a file that is not MCAP exits 1.
#     The recorder was started without --scenario: it says once that the recording has no manifest,
#     and fcs-export says what metrics.json is missing.
#   record_run.sh sigkill BIN_DIR JS_DIR WORK_DIR DOMAIN
#     SIGKILL mid-run: fcs-export reads the prefix (exit 3, "not closed"), and its trace.csv holds
#     at least 2000 steps, equal to the plant's rows of the same steps; the manifest, written
#     first, survives: metrics.json is written without --scenario.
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

# compare_metrics PLANT.json EXPORTED.json: equal but for the latencies each measures its own way.
compare_metrics() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
a.pop("loop_latency_us", None)
b.pop("recorded_loop_latency_us", None)
if a != b:
    sys.exit(f"FAIL: exported metrics differ:\n{a}\n{b}")
PY
}

if [[ $case_name == paper ]]; then
  # The launcher starts fcs-record with the run's scenario, mode, services config and run id.
  FCS_BIN_DIR=$bin "$repo/deploy/launch.sh" --scenario "$scenario" --domain "$domain" --out "$work/run" \
    --record "$work/run.mcap" >"$work/launch.log" 2>&1 || fail "the run failed: $(tail -5 "$work/launch.log")"
  cat "$work/run/record.log"
  node "$js/check-mcap.js" "$work/run.mcap" --trace "$work/run/trace.csv" --trace-complete \
    --attachments-out "$work/attachments"

  # Every published loop sample was recorded: 20000 per loop topic, nothing lost, rejected, missing
  # from the sequence or missed before matching (fcs-record's summary adds those after the count).
  for t in aircraft_state reference virtual_command surface_command surface_state; do
    grep -Eq "^  fcs/$t +20000 messages$" "$work/run/record.log" ||
      fail "fcs/$t: not 20000 messages without loss: $(grep "fcs/$t " "$work/run/record.log")"
  done

  # The manifest, as the official reader reads it: the run's identity, and exactly its config files
  # (those the scenario's load read, and every allocator preset a live change can pick).
  files=(scenarios/paper-none.yaml aircraft/ice101.yaml actuators/none.yaml controllers/adaptive_nn.yaml
    services.yaml qos/fcs_profiles.xml)
  for f in "$repo"/config/allocators/*.yaml; do files+=("allocators/${f##*/}"); done
  grep -q "run manifest: scenarios/paper-none.yaml and $((${#files[@]} - 1)) other config files" "$work/run/record.log" ||
    fail "fcs-record did not write the run manifest: $(grep "run manifest" "$work/run/record.log")"
  for f in "${files[@]}"; do
    cmp "$repo/config/$f" "$work/attachments/config/$f" || fail "attachment config/$f differs from config/$f"
  done
  held=$(cd "$work/attachments" && find . -type f ! -name metadata.json | sort | tr '\n' ' ')
  expected=$(printf './config/%s\n' "${files[@]}" | sort | tr '\n' ' ')
  [[ $held == "$expected" ]] || fail "the recording's config attachments are [$held], expected [$expected]"
  python3 - "$work/attachments/metadata.json" "$(cat "$work/run/run_id")" "${files[@]}" <<'PY'
import json, sys
records = [r for r in json.load(open(sys.argv[1])) if r["name"] == "fcs.run"]
if len(records) != 1:
    sys.exit(f"FAIL: {len(records)} fcs.run metadata records")
m = records[0]["metadata"]
want = {"manifest_version": "1", "run_id": sys.argv[2], "mode": "lockstep",
        "scenario_path": "scenarios/paper-none.yaml", "services_config_path": "services.yaml",
        "qos_profile_path": "qos/fcs_profiles.xml", "config_files": "\n".join(sorted(sys.argv[3:]))}
bad = {k: (m.get(k), v) for k, v in want.items() if m.get(k) != v}
if bad or not m.get("code_version"):
    sys.exit(f"FAIL: fcs.run differs (got, expected): {bad}, code_version {m.get('code_version')!r}")
PY

  # fcs-export needs no --scenario: the manifest's, materialized in a temporary directory it removes.
  mkdir -p "$work/tmp"
  TMPDIR=$work/tmp "$bin/fcs-export" "$work/run.mcap" --out "$work/export" >"$work/export.log" 2>&1 ||
    fail "fcs-export failed: $(cat "$work/export.log")"
  cat "$work/export.log"
  grep -q "scenario scenarios/paper-none.yaml from the recording's run manifest (run $(cat "$work/run/run_id"), lockstep" \
    "$work/export.log" || fail "fcs-export did not take the scenario from the manifest"
  [[ -z $(ls -A "$work/tmp") ]] || fail "fcs-export left its temporary directory: $(ls -A "$work/tmp")"
  cmp "$work/run/trace.csv" "$work/export/trace.csv" || fail "exported trace.csv differs from the plant's"
  compare_metrics "$work/run/metrics.json" "$work/export/metrics.json"
  for t in aircraft_state reference virtual_command surface_command surface_state surface_health fault_command service_status; do
    [[ -f $work/export/$t.csv ]] || fail "fcs-export wrote no $t.csv"
  done
  # --scenario overrides the manifest (metrics.json carries the scenario's name).
  "$bin/fcs-export" "$work/run.mcap" --out "$work/export-other" --scenario "$repo/config/scenarios/paper-deadzone.yaml" \
    >"$work/export-other.log" 2>&1 || fail "fcs-export --scenario failed: $(cat "$work/export-other.log")"
  ! grep -q "from the recording's run manifest" "$work/export-other.log" || fail "--scenario did not override the manifest"
  grep -q '"paper-deadzone"' "$work/export-other/metrics.json" || fail "metrics.json of --scenario does not name it"
  echo "paper: recorded through launch.sh --record, checked by @mcap/core, equal to trace.csv, manifest complete;" \
    "export without --scenario round-trips trace.csv and metrics.json"
  exit 0
fi

# The other cases start their recorder themselves: sigkill kills it mid-run.
recorder_args=()
[[ $case_name == sigkill ]] && recorder_args=(--scenario "$scenario" --mode lockstep)

"$bin/fcs-record" -o "$work/run.mcap" --domain "$domain" "${recorder_args[@]}" -q >"$work/record.log" 2>&1 &
recorder=$!
launcher=""
# shellcheck disable=SC2317 # run by the EXIT trap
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
  # The manifest comes first in the file: the killed recording keeps it.
  grep -q "from the recording's run manifest" "$work/export.log" || fail "the killed recording lost its manifest"
  grep -q '"paper-none"' "$work/export/metrics.json" || fail "no metrics.json from the killed recording's manifest"
  echo "sigkill: steps 0..$((rows - 1)) recovered, equal to the plant's trace.csv; the manifest survived"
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
  # Recorded without --scenario: fcs-record said so once, and fcs-export says what metrics.json lacks.
  n=$(grep -c "no --scenario: the recording holds no run manifest" "$work/record.log" || true)
  ((n == 1)) || fail "fcs-record reported the missing manifest $n times, expected once"
  "$bin/fcs-export" "$work/run.mcap" --out "$work/export" --topics service_status >"$work/export.log" 2>&1 ||
    fail "fcs-export failed: $(cat "$work/export.log")"
  grep -q "metrics: not written (they need the run's aircraft: the recording holds no usable run manifest, give --scenario FILE)" \
    "$work/export.log" || fail "fcs-export did not say what metrics.json lacks: $(cat "$work/export.log")"
  echo "replay: the live allocator reproduced all 20000 recorded surface commands; damage and differences reported"
  exit 0
fi
fail "unknown case '$case_name' (paper, sigkill or replay)"
