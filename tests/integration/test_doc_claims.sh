#!/usr/bin/env bash
# What the docs say, checked against what the programs do (each was found untrue once):
#   - SECURITY.md's grants listing is what `fcs-config bus --format grants` prints;
#   - INTEROP.md's topic table has every topic of the bus table, once;
#   - RECORDING.md's "default: all N" for fcs-record --topics counts the bus table's topics;
#   - check-mcap.js (RECORDING.md) without its packages says how to install them, exit 2;
#   - a campaign shard's shard.json names its last run (inclusive), as runs.csv numbers it.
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
note "SECURITY.md's grants, INTEROP.md's topics, RECORDING.md's topic count, check-mcap.js's hint and shard.json's last run are true"
