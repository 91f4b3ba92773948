#!/usr/bin/env bash
# fcs-campaign end to end: the outputs are byte-identical for 1 and 2 threads, for shards joined by
# `merge` and for shards run by GNU parallel; a zero-dispersion campaign gives fcs-sim's metrics.json
# numbers; worst-run trees re-flown by fcs-sim give the campaign's rows; bad input exits 2 naming the key.
set -euo pipefail

src=${FCS_SOURCE_DIR:?FCS_SOURCE_DIR is not set}
bin=${FCS_BIN_DIR:?FCS_BIN_DIR is not set}
campaign=$bin/fcs-campaign
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
command -v parallel >/dev/null || fail "GNU parallel is not installed (deploy/install-deps.sh installs it)"

# A private copy of config/ with the test campaigns beside the shipped ones.
cp -r "$src/config" "$tmp/config"
cp "$src"/tests/campaign/campaigns/*.yaml "$tmp/config/campaigns/"
ci=$tmp/config/campaigns/ci-deadzone.yaml
runs=24
seed=11

same_outputs() {  # same_outputs DIR_A DIR_B: every file the campaign writes, byte for byte
  for f in runs.csv envelope.csv summary.json shard.json; do
    cmp -s "$1/$f" "$2/$f" || fail "$1/$f and $2/$f differ"
  done
  diff -r "$1/worst" "$2/worst" >/dev/null || fail "$1/worst and $2/worst differ"
}

echo "== threads: 1 and 2"
"$campaign" --campaign "$ci" --runs $runs --seed $seed --threads 1 --out "$tmp/t1" --quiet --no-plots
"$campaign" --campaign "$ci" --runs $runs --seed $seed --threads 2 --out "$tmp/t2" --quiet --no-plots
same_outputs "$tmp/t1" "$tmp/t2"
[[ $(wc -l <"$tmp/t1/runs.csv") -eq $((runs + 1)) ]] || fail "runs.csv has not $runs rows"

echo "== shards 0/3 1/3 2/3 + merge"
for i in 0 1 2; do
  "$campaign" --campaign "$ci" --runs $runs --seed $seed --shard $i/3 --threads 1 --out "$tmp/s$i" --quiet --no-plots
done
[[ ! -e $tmp/s0/summary.json ]] || fail "a shard wrote summary.json"
"$campaign" merge "$tmp/s2" "$tmp/s0" "$tmp/s1" --out "$tmp/merged" --quiet --no-plots
same_outputs "$tmp/t1" "$tmp/merged"

echo "== GNU parallel: 4 shards as 4 jobs, then merge (with plots)"
parallel --halt now,fail=1 -j2 "$campaign" --campaign "$ci" --runs $runs --seed $seed --shard {}/4 --threads 1 \
  --out "$tmp/p{}" --quiet --no-plots ::: 0 1 2 3
"$campaign" merge "$tmp"/p{0,1,2,3} --out "$tmp/pmerged" --quiet
same_outputs "$tmp/t1" "$tmp/pmerged"
for png in rms-histograms envelope paired sensitivity; do
  [[ -s $tmp/pmerged/plots/$png.png ]] || fail "no plots/$png.png"
done

echo "== merge refuses a missing shard"
set +e
out=$("$campaign" merge "$tmp/p0" "$tmp/p1" "$tmp/p3" --out "$tmp/bad" --quiet --no-plots 2>&1)
rc=$?
set -e
[[ $rc -eq 1 && $out == *"shard 2/4 is missing or repeated (shards given: 0, 1, 3)"* ]] || fail "merge of 3 of 4 shards: exit $rc, '$out'"

echo "== zero dispersion: fcs-sim's numbers"
"$campaign" --campaign "$tmp/config/campaigns/ci-nominal.yaml" --runs 2 --seed 1 --out "$tmp/nominal" --quiet --no-plots
for s in paper-deadzone paper-deadzone-baseline; do
  "$bin/fcs-sim" --scenario "$tmp/config/scenarios/$s.yaml" --out "$tmp/sim-$s" --quiet
done

for run in 0 1; do
  $py "$src/tests/campaign/compare_metrics.py" "$tmp/nominal/runs.csv" $run adaptive_nn "$tmp/sim-paper-deadzone/metrics.json" || fail "nominal run $run"
  $py "$src/tests/campaign/compare_metrics.py" "$tmp/nominal/runs.csv" $run baseline "$tmp/sim-paper-deadzone-baseline/metrics.json" || fail "nominal run $run"
done

echo "== worst runs re-flown by fcs-sim"
mapfile -t worst < <($py - "$tmp/t1/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
seen = set()
for variant, v in s["per_variant"].items():
    for metric, runs in v["worst"].items():
        for w in runs[:1]:
            if (variant, w["run"]) not in seen:
                seen.add((variant, w["run"]))
                print(variant, w["run"], w["scenario"])
EOF
)
[[ ${#worst[@]} -ge 2 ]] || fail "summary.json lists fewer than 2 worst runs"
for entry in "${worst[@]}"; do
  read -r variant run scenario <<<"$entry"
  # The tree is self-contained: fly it from a copy elsewhere.
  cp -r "$tmp/t1/$(dirname "$(dirname "$scenario")")" "$tmp/tree-$variant-$run"
  [[ -f $tmp/tree-$variant-$run/services.yaml ]] || fail "the tree of run $run ($variant) has no services.yaml"
  # fcs-sim exits 1 for an unbounded run; its metrics.json is written all the same.
  "$bin/fcs-sim" --scenario "$tmp/tree-$variant-$run/scenarios/$(basename "$scenario")" --out "$tmp/refly-$variant-$run" --quiet || true
  $py "$src/tests/campaign/compare_metrics.py" "$tmp/t1/runs.csv" "$run" "$variant" "$tmp/refly-$variant-$run/metrics.json" || fail "worst run $run ($variant)"
done

echo "== bad input exits 2 naming the key"
sed 's/actuator.dead_zone_width_rad: {distribution: uniform, min: 0.0125/actuator.dead_zone_width_rad: {distribution: uniform, min: -0.01/' \
  "$ci" >"$tmp/config/campaigns/bad.yaml"
set +e
out=$("$campaign" --campaign "$tmp/config/campaigns/bad.yaml" --runs 2 --seed 1 --out "$tmp/bad" 2>&1)
rc=$?
set -e
[[ $rc -eq 2 && $out == *"key 'dispersions.actuator.dead_zone_width_rad.min': expected a number > 0"*"got '-0.01'"* ]] ||
  fail "negative width: exit $rc, '$out'"
for args in "--runs 4 --shard 3/3" "--runs 4 --shard 1" "--runs 0" "--runs 4 --threads 0"; do
  set +e
  # shellcheck disable=SC2086
  out=$("$campaign" --campaign "$ci" --seed 1 --out "$tmp/bad" $args 2>&1)
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "'$args': exit $rc, '$out'"
done
echo "PASS"
