#!/usr/bin/env bash
# What the docs say, checked against what the programs do (each was found untrue once):
#   - SECURITY.md's grants listing is what `fcs-config bus --format grants` prints;
#   - INTEROP.md's topic table has every topic of the bus table, once;
#   - RECORDING.md's "default: all N" for fcs-record --topics counts the bus table's topics;
#   - check-mcap.js (RECORDING.md) without its packages says how to install them, exit 2;
#   - a campaign shard's shard.json names its last run (inclusive), as runs.csv numbers it;
#   - every "`key` (VALUE UNIT)" in docs/*.md and README.md naming a key of config/services.yaml
#     (by its path or its last part) gives the value fcs-config reads there, in the key's unit.
# Joins no bus.
source "$(dirname "$0")/lib.sh"
config=$FCS_BIN_DIR/fcs-config
docs=$FCS_SOURCE_DIR/docs

# SECURITY.md: the block after "$ build/bin/fcs-config bus --format grants".
listed=$(awk '/^\$ build\/bin\/fcs-config bus --format grants$/ { on = 1; next } on && /^```/ { exit } on' "$docs/SECURITY.md")
diff <(echo "$listed") <("$config" bus --format grants) >"$work/grants.diff" ||
  fail "SECURITY.md's grants listing differs from fcs-config bus --format grants: $(cat "$work/grants.diff")"

# INTEROP.md: the rows of the table "| Topic | Type | Key | Written by |".
topics=$("$config" bus --format topics)
# shellcheck disable=SC2016 # the backquotes are Markdown's, not the shell's
rows=$(awk '/^\| Topic \| Type \| Key \| Written by \|/ { on = 1; next } on && !/^\|/ { exit } on && /^\| `/' "$docs/INTEROP.md" |
  sed 's/^| `\([^`]*\)`.*/\1/')
diff <(sort <<<"$topics") <(sort <<<"$rows") >"$work/interop.diff" ||
  fail "INTEROP.md's topic table is not the bus table's topics: $(cat "$work/interop.diff")"

# RECORDING.md: "--topics ... (default: all N)".
words=(zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen)
n=$(grep -c . <<<"$topics")
grep -q "(default: all ${words[$n]})" "$docs/RECORDING.md" ||
  fail "RECORDING.md does not say fcs-record records all ${words[$n]} topics by default: $(grep -o '(default: all [a-z]*)' "$docs/RECORDING.md")"

# check-mcap.js, copied where no packages are.
mkdir -p "$work/js"
cp "$FCS_SOURCE_DIR/tests/mcap/js/check-mcap.js" "$FCS_SOURCE_DIR/tests/mcap/js/values.js" "$work/js/"
if command -v node >/dev/null; then
  rc=0
  node "$work/js/check-mcap.js" "$work/none.mcap" >"$work/check.out" 2>&1 || rc=$?
  { [[ $rc -eq 2 ]] && grep -q "not installed beside this script: run 'npm ci' in $work/js" "$work/check.out"; } ||
    fail "check-mcap.js without its packages: exit $rc: $(cat "$work/check.out")"
fi

# shard.json: shard 1 of 2 of 4 runs holds runs 2 and 3 (a campaign file resolves ../scenarios).
mkdir -p "$work/config/campaigns"
for d in "$FCS_SOURCE_DIR"/config/*/; do
  [[ $(basename "$d") == campaigns ]] || ln -s "$d" "$work/config/$(basename "$d")"
done
ln -s "$FCS_SOURCE_DIR/config/services.yaml" "$work/config/services.yaml"
cp "$FCS_SOURCE_DIR/tests/campaign/campaigns/ci-nominal.yaml" "$work/config/campaigns/"
"$FCS_BIN_DIR/fcs-campaign" --campaign "$work/config/campaigns/ci-nominal.yaml" --runs 4 --seed 1 \
  --shard 1/2 --out "$work/shard" --quiet --no-plots >"$work/campaign.out" 2>&1 ||
  fail "fcs-campaign --shard 1/2 exited $?: $(cat "$work/campaign.out")"
/usr/bin/python3 - "$work/shard" <<'EOF' || fail "shard.json: $(cat "$work/shard/shard.json")"
import csv, json, sys
s = json.load(open(sys.argv[1] + "/shard.json"))["shard"]
runs = sorted({int(r["run"]) for r in csv.DictReader(open(sys.argv[1] + "/runs.csv"))})
assert (s["first_run"], s["last_run"]) == (runs[0], runs[-1]) == (2, 3), (s, runs)
EOF
# "`key` (VALUE UNIT)": the keys of services.yaml (2-space YAML: the paths from its indentation),
# their values as fcs-config validates them.
/usr/bin/python3 - "$config" "$FCS_SOURCE_DIR" <<'EOF' >"$work/keys.out" 2>&1 || fail "$(cat "$work/keys.out")"
import glob, os, re, subprocess, sys
config, root = sys.argv[1], sys.argv[2]
services = os.path.join(root, "config", "services.yaml")
paths, stack = [], []
for line in open(services, encoding="utf-8"):
    m = re.match(r"^( *)([a-z_0-9]+):", line)
    if not m:
        continue
    depth = len(m.group(1)) // 2
    stack[depth:] = [m.group(2)]
    paths.append(".".join(stack))
to_unit = {"s": 1.0, "ms": 1e-3, "µs": 1e-6, "us": 1e-6}
claim = re.compile(r"`([a-z_][a-z_0-9.]*_(s|ms|us))` \(([0-9.]+) ?(s|ms|µs)\)")
checked, wrong = 0, []
for doc in sorted(glob.glob(os.path.join(root, "docs", "*.md")) + [os.path.join(root, "README.md")]):
    for n, line in enumerate(open(doc, encoding="utf-8"), 1):
        for key, key_unit, value, unit in claim.findall(line):
            found = [p for p in paths if p == key or p.endswith("." + key)]
            if len(found) != 1:
                continue  # not a services.yaml key (a scenario's step_s), or ambiguous
            got = subprocess.run([config, "get", "services", services, found[0]], stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, universal_newlines=True, check=True).stdout.strip()
            said = float(value) * to_unit[unit] / to_unit[key_unit]
            checked += 1
            if abs(float(got) - said) > 1e-9 * max(1.0, abs(said)):
                wrong.append("%s:%d: `%s` (%s %s), but %s is %s" % (os.path.relpath(doc, root), n, key, value,
                                                                   unit, found[0], got))
if wrong or checked < 10:
    sys.exit("docs restate services.yaml wrongly (%d checked):\n%s" % (checked, "\n".join(wrong)))
print(checked)
EOF
note "SECURITY.md's grants, INTEROP.md's topics, RECORDING.md's topic count, check-mcap.js's hint, shard.json's last run and $(cat "$work/keys.out") restated services.yaml values are true"
