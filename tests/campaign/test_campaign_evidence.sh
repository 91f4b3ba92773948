#!/usr/bin/env bash
# fcs-campaign as evidence, end to end, one part per ctest entry:
#   summary  summary.json's bounds are the Clopper-Pearson bounds of its counts (scipy's beta quantiles)
#   until    --until stops at a checkpoint and writes what a fixed campaign of that many runs writes
#   resume   a campaign killed with SIGKILL mid-run and resumed equals an uninterrupted one
#   sensitivity  summary.json's rank correlations are scipy's Spearman rho of runs.csv's columns
#   fdir     kind fdir: detection, isolation, latency and false-alarm tables are runs.csv's cells counted
#   rerun    rerun DIR --runs LIST re-flies runs into config trees whose trace and metrics are the rows'
set -euo pipefail

part=${1:?usage: test_campaign_evidence.sh summary|sensitivity|until|resume|rerun|fdir}
src=${FCS_SOURCE_DIR:?FCS_SOURCE_DIR is not set}
bin=${FCS_BIN_DIR:?FCS_BIN_DIR is not set}
campaign=$bin/fcs-campaign
py=/usr/bin/python3
tmp=$(mktemp -d)
pid=
trap '[[ -n $pid ]] && kill -9 "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# A private copy of config/ with the test campaigns; ci-deadzone checks --until every 10 runs.
cp -r "$src/config" "$tmp/config"
cp "$src"/tests/campaign/campaigns/*.yaml "$tmp/config/campaigns/"
ci=$tmp/config/campaigns/ci-deadzone.yaml
printf 'statistics: {confidence: 0.95, bootstrap_resamples: 200, until_check_every: 10}\n' >>"$ci"

same() {  # same DIR_A DIR_B FILE...: byte for byte
  local a=$1 b=$2
  shift 2
  for f in "$@"; do
    cmp -s "$a/$f" "$b/$f" || fail "$a/$f and $b/$f differ"
  done
}
same_outputs() {  # every file a campaign writes, summary.json included
  same "$1" "$2" runs.csv envelope.csv shard.json summary.json
  diff -r "$1/worst" "$2/worst" >/dev/null || fail "$1/worst and $2/worst differ"
}
kill_after() {  # kill_after DIR RECORDS ARGS...: fcs-campaign ARGS --out DIR, SIGKILLed once DIR's journal has RECORDS runs
  local dir=$1 records=$2
  shift 2
  "$campaign" "$@" --out "$dir" --quiet --no-plots &
  pid=$!
  for _ in $(seq 1 3000); do
    [[ -s $dir/runs.journal && $(grep -c '^@end ' "$dir/runs.journal") -ge $records ]] && break
    sleep 0.01
  done
  kill -9 "$pid"
  wait "$pid" 2>/dev/null || true
  pid=
}
expect_exit() {  # expect_exit CODE TEXT CMD...: exits CODE, saying TEXT
  local code=$1 text=$2
  shift 2
  set +e
  out=$("$@" 2>&1)
  rc=$?
  set -e
  [[ $rc -eq $code && $out == *"$text"* ]] || fail "$*: exit $rc (expected $code), '$out' (expected '$text')"
}

case $part in
summary)
  "$campaign" --campaign "$ci" --runs 40 --seed 3 --threads 2 --out "$tmp/s" --quiet --no-plots
  $py - "$tmp/s/summary.json" <<'EOF' || fail "summary.json's bounds"
import json, math, sys
from scipy.stats import beta
s = json.load(open(sys.argv[1]))
conf = s["statistics"]["confidence"]
assert conf == 0.95, conf
a = 1 - conf
def check(what, b):
    k, n = b["k"], b["n"]
    lo = 0.0 if k == 0 else beta.ppf(a / 2, k, n - k + 1)
    hi = 1.0 if k == n else beta.ppf(1 - a / 2, k + 1, n - k)
    ub = 1.0 if k == n else beta.ppf(1 - a, k + 1, n - k)
    lb = 0.0 if k == 0 else beta.ppf(a, k, n - k + 1)
    if k == 0:  # the bound a user quotes for "none in N"
        assert abs(b["upper_bound"] - (1 - a ** (1 / n))) < 1e-12, (what, b)
    for got, want in ((b["interval"][0], lo), (b["interval"][1], hi), (b["upper_bound"], ub), (b["lower_bound"], lb)):
        assert abs(got - want) <= 1e-9 * max(want, 1e-300), (what, b, lo, hi, ub, lb)
    assert b["estimate"] == k / n, (what, b)
checked = zeros = 0
for v, p in s["per_variant"].items():
    assert p["departed"]["n"] == p["flown"] == 40, (v, p["departed"])
    assert p["departed"]["k"] == len(p["departed_runs"]), (v, p["departed"])
    for name in ("bounded", "departed"):
        check(v + "." + name, p[name])
        checked += 1
    for name, b in p["departed_by"].items():
        check(v + ".departed_by." + name, b)
        zeros += b["k"] == 0
        checked += 1
    for m, st in p["metrics"].items():
        for q in ("mean", "p50", "p95", "p99"):
            lo, hi = st["interval"][q]
            if st["count"] > st["non_finite"] and not st[q] is None and math.isfinite(st[q]):
                assert lo <= hi, (v, m, q, st)
for v, p in s["paired"].items():
    for m, q in p["metrics"].items():
        check(v + " paired " + m, q["reference_lower"])
        lo, hi = q["difference"]["interval"]["mean"]
        assert lo <= q["difference"]["mean"] <= hi, (v, m, q["difference"])
        checked += 1
    d = p["departed"]
    assert d["interval"][0] <= d["difference"] <= d["interval"][1], (v, d)
assert zeros >= 1, "no proportion with 0 of N to check the closed form on"
print("checked", checked, "proportions,", zeros, "of them 0 of N")
EOF
  # The bootstrap is seeded: the same summary on 1 thread.
  "$campaign" --campaign "$ci" --runs 40 --seed 3 --threads 1 --out "$tmp/s1" --quiet --no-plots
  same_outputs "$tmp/s" "$tmp/s1"
  ;;

sensitivity)
  "$campaign" --campaign "$ci" --runs 60 --seed 4 --threads 2 --out "$tmp/s" --quiet --no-plots
  $py - "$tmp/s/summary.json" "$tmp/s/runs.csv" <<'EOF' || fail "summary.json's sensitivity"
import csv, json, math, sys
from scipy.stats import spearmanr
s = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
sens, lim = s["sensitivity"], s["departure"]
def column(name):  # a parameter's values per run, or (name=value) its indicator; None where it has none
    if "=" in name:
        key, value = name.split("=", 1)
        return [None if r[key] == "" else float(r[key] == value) for r in rows]
    return [None if r[name] == "" else float(r[name]) for r in rows]
def departed(r, v):
    if r[v + ".error"]:
        return None
    return float(r[v + ".bounded"] != "true" or not (float(r[v + ".max_abs.alpha_deg"]) <= lim["max_abs_alpha_deg"]
                 and float(r[v + ".max_abs.beta_deg"]) <= lim["max_abs_beta_deg"]
                 and float(r[v + ".max_abs.p_deg_s"]) <= lim["max_abs_p_deg_s"]))
def rho(x, y):
    pairs = [(a, b) for a, b in zip(x, y) if a is not None and b is not None and not math.isnan(b)]
    if len(pairs) < 3 or len(set(a for a, _ in pairs)) < 2 or len(set(b for _, b in pairs)) < 2:
        return None
    return spearmanr([a for a, _ in pairs], [b for _, b in pairs]).correlation
names = sens["parameters"]
assert "actuator.slope" in names and "faults[0].type=stuck" in names, names
checked = 0
for v, per in sens["per_variant"].items():
    outcomes = {"departed": [departed(r, v) for r in rows]}
    for m in ("rms.alpha_deg", "rms.beta_deg", "max_abs.p_deg_s", "allocation_error_rms"):
        outcomes[m] = [None if r[v + ".error"] else float(r[v + "." + m]) for r in rows]
    for outcome, y in outcomes.items():
        got = per[outcome]
        assert len(got) == len(names), (v, outcome)
        for name, g in zip(names, got):
            want = rho(column(name), y)
            assert (g is None) == (want is None) and (g is None or abs(g - want) < 1e-12), (v, outcome, name, g, want)
            checked += 1
    # The departure drivers: the largest |rho| with departing, first.
    drivers = per["departure_drivers"]
    finite = sorted((abs(x) for x in per["departed"] if x is not None and x != 0), reverse=True)
    assert [abs(d["rho"]) for d in drivers] == finite[:len(drivers)], (v, drivers)
print("checked", checked, "rank correlations against scipy")
EOF
  ;;

until)
  # A target met at a checkpoint before the cap: the runs are those of the fixed campaign of that length.
  target='departed.upper<0.3'
  "$campaign" --campaign "$ci" --runs 200 --seed 11 --threads 2 --until "$target" --out "$tmp/u2" --quiet --no-plots
  stopped=$($py -c 'import json, sys; s = json.load(open(sys.argv[1]))["stopping"]; assert s["target_met"], s
print(s["stopped_at"])' "$tmp/u2/summary.json")
  [[ $stopped -gt 10 && $stopped -lt 200 && $((stopped % 10)) -eq 0 ]] || fail "--until stopped at $stopped runs"
  reason=$($py -c 'import json, sys; print(json.load(open(sys.argv[1]))["stopping"]["reason"])' "$tmp/u2/summary.json")
  [[ $reason == "stopped at $stopped runs, the first check at which every target held: $target met ("* ]] ||
    fail "stopping reason: '$reason'"
  # At the checkpoint before, the target did not hold (read from the fixed campaign of that length).
  "$campaign" --campaign "$ci" --runs $((stopped - 10)) --seed 11 --threads 2 --out "$tmp/before" --quiet --no-plots
  $py - "$tmp/before/summary.json" <<'EOF' || fail "the target already held at the check before the stop"
import json, sys
s = json.load(open(sys.argv[1]))
assert max(p["departed"]["upper_bound"] for p in s["per_variant"].values()) >= 0.3, s["per_variant"]
EOF
  "$campaign" --campaign "$ci" --runs "$stopped" --seed 11 --threads 1 --out "$tmp/fixed" --quiet --no-plots
  same "$tmp/u2" "$tmp/fixed" runs.csv envelope.csv shard.json
  diff -r "$tmp/u2/worst" "$tmp/fixed/worst" >/dev/null || fail "worst/ differs from the fixed campaign's"
  # summary.json too, but for how the campaign stopped.
  $py - "$tmp/u2/summary.json" "$tmp/fixed/summary.json" <<'EOF' || fail "summary.json differs beyond 'stopping'"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["stopping"] == {"rule": "fixed", "runs": a["stopping"]["stopped_at"]}, b["stopping"]
a.pop("stopping"), b.pop("stopping")
assert a == b
EOF
  # The same stop on 1 thread, byte for byte.
  "$campaign" --campaign "$ci" --runs 200 --seed 11 --threads 1 --until "$target" --out "$tmp/u1" --quiet --no-plots
  same_outputs "$tmp/u1" "$tmp/u2"
  # A target not met by the cap: every run flown, and the summary says so.
  "$campaign" --campaign "$ci" --runs 25 --seed 11 --threads 2 --until 'baseline.departed.upper<0.001' \
    --out "$tmp/cap" --quiet --no-plots
  $py - "$tmp/cap/summary.json" <<'EOF' || fail "cap: summary.json's stopping"
import json, sys
s = json.load(open(sys.argv[1]))["stopping"]
assert s["stopped_at"] == 25 and not s["target_met"], s
assert s["reason"].startswith("the cap of 25 runs was reached: baseline.departed.upper<0.001 not met (baseline "), s
EOF
  [[ $(wc -l <"$tmp/cap/runs.csv") -eq 26 ]] || fail "cap: runs.csv has not 25 rows"
  expect_exit 2 "the measure 'width' is not upper, lower or halfwidth" \
    "$campaign" --campaign "$ci" --runs 20 --seed 1 --until 'departed.width<0.1' --out "$tmp/bad" --quiet
  expect_exit 2 "'rms.gamma.p95' is not departed, bounded, false_alarm or a real metric" \
    "$campaign" --campaign "$ci" --runs 20 --seed 1 --until 'rms.gamma.p95.halfwidth<0.1' --out "$tmp/bad" --quiet
  expect_exit 2 "--until stops a whole campaign" \
    "$campaign" --campaign "$ci" --runs 20 --seed 1 --shard 0/2 --until 'departed.upper<0.1' --out "$tmp/bad" --quiet
  ;;

resume)
  runs=300
  "$campaign" --campaign "$ci" --runs $runs --seed 5 --threads 2 --out "$tmp/full" --quiet --no-plots
  # Killed after at least 40 runs are journaled, well before the end (it flies about 100 runs/s per thread).
  kill_after "$tmp/k" 40 --campaign "$ci" --runs $runs --seed 5 --threads 2
  [[ -f $tmp/k/progress.json && ! -e $tmp/k/runs.csv ]] || fail "the campaign finished before it was killed"
  journaled=$(grep -c '^@end ' "$tmp/k/runs.journal")
  # A torn last record (a write cut short) is dropped and its run flown again.
  printf '@run 9999 120 0\nrun,half a row' >>"$tmp/k/runs.journal"
  out=$("$campaign" resume "$tmp/k" --threads 1 --no-plots)
  [[ $out == *"resumed: $journaled runs were in the journal, $((runs - journaled)) flown now"* ]] ||
    fail "resume said '$out' ($journaled runs were journaled)"
  same_outputs "$tmp/k" "$tmp/full"
  [[ ! -e $tmp/k/runs.journal && ! -e $tmp/k/progress.json ]] || fail "resume left its journal behind"
  expect_exit 2 "holds no unfinished campaign (no progress.json; its campaign is finished)" \
    "$campaign" resume "$tmp/k" --no-plots
  # An --until campaign resumes to the same stop.
  "$campaign" --campaign "$ci" --runs 200 --seed 11 --threads 2 --until 'departed.upper<0.3' --out "$tmp/u" \
    --quiet --no-plots
  kill_after "$tmp/uk" 15 --campaign "$ci" --runs 200 --seed 11 --threads 2 --until 'departed.upper<0.3'
  if [[ -f $tmp/uk/progress.json ]]; then
    "$campaign" resume "$tmp/uk" --threads 1 --quiet --no-plots
    same_outputs "$tmp/uk" "$tmp/u"
  else
    echo "note: the --until campaign finished before it was killed; its resume is not tested this time"
  fi
  # The campaign file changed since the campaign started: refused, naming it.
  kill_after "$tmp/c" 1 --campaign "$ci" --runs $runs --seed 5 --threads 1
  if [[ -f $tmp/c/progress.json ]]; then
    sed -i 's/max: 0.024}/max: 0.025}/' "$ci"
    expect_exit 1 "its runs were started from another version of $ci" "$campaign" resume "$tmp/c" --no-plots
  fi
  ;;

rerun)
  "$campaign" --campaign "$ci" --runs 12 --seed 7 --threads 2 --out "$tmp/c" --quiet --no-plots
  out=$("$campaign" rerun "$tmp/c" --runs 2,5-6 --out "$tmp/r")
  [[ $(grep -c "(as in the campaign's row)" <<<"$out") -eq 6 ]] || fail "rerun: '$out'"
  for run in 2 5 6; do
    for v in adaptive_nn baseline; do
      d=$tmp/r/$v/run-$(printf %06d $run)
      [[ $(wc -l <"$d/trace.csv") -gt 100 ]] || fail "rerun $run $v: no trace"
      $py "$src/tests/campaign/compare_metrics.py" "$tmp/c/runs.csv" $run $v "$d/metrics.json" || fail "rerun $run $v: metrics.json"
      # The tree is fcs-sim's scenario: fcs-sim re-flies it to the same trace (exit 1 if unbounded).
      "$bin/fcs-sim" --scenario "$d/scenarios/ci-deadzone-run-$(printf %06d $run)-$v.yaml" --out "$tmp/sim" --quiet || true
      cmp -s "$tmp/sim/trace.csv" "$d/trace.csv" || fail "rerun $run $v: fcs-sim flies the tree to another trace"
    done
  done
  "$campaign" rerun "$tmp/c" --runs 3 --variant baseline --out "$tmp/r1" --quiet
  [[ -d $tmp/r1/baseline/run-000003 && ! -e $tmp/r1/adaptive_nn ]] || fail "--variant baseline"
  expect_exit 2 "run 12 is not one of $tmp/c's runs (0 to 11)" "$campaign" rerun "$tmp/c" --runs 11-12
  expect_exit 2 "'3,x': 'x' is not a run number" "$campaign" rerun "$tmp/c" --runs 3,x
  expect_exit 2 "has no variant 'nope'" "$campaign" rerun "$tmp/c" --runs 3 --variant nope
  ;;

fdir)
  # kind fdir: one drawn fault per run; its tables are runs.csv's fdir cells counted, with their bounds.
  fd=$tmp/config/campaigns/ci-fdir.yaml
  "$campaign" --campaign "$fd" --runs 60 --seed 3 --threads 2 --out "$tmp/f" --quiet --no-plots
  # And with no drawn fault: every detection is a false alarm.
  sed '/^faults:/,/^envelope_period_s:/{/^envelope_period_s:/!d}' "$fd" | sed 's/^name: ci-fdir/name: ci-fdir-nominal\nfaults: []/' \
    >"$tmp/config/campaigns/ci-fdir-nominal.yaml"
  "$campaign" --campaign "$tmp/config/campaigns/ci-fdir-nominal.yaml" --runs 50 --seed 3 --threads 2 --out "$tmp/n" \
    --quiet --no-plots
  $py - "$tmp/f" "$tmp/n" <<'EOF' || fail "the fdir tables"
import collections, csv, json, math, sys
from scipy.stats import beta
EXPECTED = {"stuck": "stuck", "hardover": "hardover", "float": "floating",
            "loss_of_effectiveness": "loss_of_effectiveness", "bias": "unknown_anomaly"}
def load(d):
    return json.load(open(d + "/summary.json")), list(csv.DictReader(open(d + "/runs.csv")))
def check_bounds(what, b, k, n, conf):
    a = 1 - conf
    assert (b["k"], b["n"]) == (k, n), (what, b, k, n)
    ub = 1.0 if k == n else beta.ppf(1 - a, k + 1, n - k)
    if k == 0:
        ub = 1 - a ** (1 / n)
    assert abs(b["upper_bound"] - ub) <= 1e-9 * ub, (what, b, ub)
def nearest_rank(sorted_values, p):
    return sorted_values[max(1, math.ceil(p / 100 * len(sorted_values))) - 1]
s, rows = load(sys.argv[1])
conf = s["statistics"]["confidence"]
groups = 0
for v, p in s["per_variant"].items():
    f = p["fdir"]
    for g in f["faults"]:
        mine = [r for r in rows if r["faults[0].type"] == g["type"] and r["faults[0].surface"] == g["surface"]
                and not r[v + ".error"]]
        det = [r for r in mine if r[v + ".fdir.faults[0].detected"] == "true"]
        assert g["injected"] == len(mine) and g["detected"] == len(det), (v, g["type"], g["surface"])
        check_bounds("missed", g["missed"], len(mine) - len(det), len(mine), conf)
        assert g["expected_condition"] == EXPECTED[g["type"]], g
        first = collections.Counter(r[v + ".fdir.faults[0].condition"] for r in det)
        if len(mine) > len(det):
            first["missed"] = len(mine) - len(det)
        assert g["condition"] == dict(first), (v, g["type"], g["surface"], g["condition"], first)
        isolated = sum(1 for r in det if r[v + ".fdir.faults[0].condition"] == EXPECTED[g["type"]])
        assert g["isolated"]["k"] == isolated and g["isolated"]["n"] == len(det), (v, g)
        lat = sorted(float(r[v + ".fdir.faults[0].latency_ms"]) for r in det)
        if lat:
            assert g["latency_ms"]["p50"] == nearest_rank(lat, 50) and g["latency_ms"]["max"] == lat[-1], (v, g)
        groups += 1
    # The confusion matrix: per injected type, the first diagnoses counted over every surface.
    conds = f["confusion"]["conditions"]
    for t, counts in f["confusion"]["first"].items():
        want = collections.Counter()
        for r in rows:
            if r["faults[0].type"] == t and not r[v + ".error"]:
                want[r[v + ".fdir.faults[0].condition"] if r[v + ".fdir.faults[0].detected"] == "true" else "missed"] += 1
        assert dict(zip(conds, counts)) == {c: want.get(c, 0) for c in conds}, (v, t, counts, want)
    fa = sum(1 for r in rows if not r[v + ".error"] and r[v + ".fdir.false_alarms"] != "0")
    check_bounds("false alarms", f["false_alarm_runs"], fa, sum(1 for r in rows if not r[v + ".error"]), conf)
assert groups >= 20, groups
# Nominal: P(a run has a false alarm) bounded; 0 in N gives 1 - 0.05^(1/N).
s, rows = load(sys.argv[2])
for v, p in s["per_variant"].items():
    f = p["fdir"]
    assert not f["faults"], f["faults"]
    fa = sum(1 for r in rows if r[v + ".fdir.false_alarms"] != "0")
    check_bounds("nominal false alarms", f["false_alarm_runs"], fa, len(rows), conf)
    print(v, "nominal: false alarms in", fa, "of", len(rows), "runs, P <=", f["false_alarm_runs"]["upper_bound"])
print("checked", groups, "(type, surface) groups")
EOF
  # The fdir cells are the flight's: rerun flies runs again and compares every cell of the row.
  out=$("$campaign" rerun "$tmp/f" --runs 0-5 --out "$tmp/r")
  [[ $(grep -c "(as in the campaign's row)" <<<"$out") -eq 12 ]] || fail "fdir rerun: '$out'"
  grep -q '"fdir"' "$tmp/r/baseline/run-000000/metrics.json" || fail "the rerun's metrics.json has no fdir"
  # The same tables on 1 thread.
  "$campaign" --campaign "$fd" --runs 60 --seed 3 --threads 1 --out "$tmp/f1" --quiet --no-plots
  same_outputs "$tmp/f" "$tmp/f1"
  ;;

*)
  fail "unknown part '$part'"
  ;;
esac
echo "PASS $part"
