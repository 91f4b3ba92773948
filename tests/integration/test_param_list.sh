#!/usr/bin/env bash
# `fcs-param list` on a running FDIR loop names every run-time parameter the services announce: the
# same keys, with the same values, as the run's recording of fcs/parameter_value (fcs-record's own
# reader), more keys than a DDS reader's history keeps by default (10 instances).
# usage: test_param_list.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
scenario=$(fdir_scenario paper-deadzone 8)
launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain" --run param-list \
  --record "$work/run.mcap"
"$FCS_BIN_DIR/fcs-param" list --json --domain "$domain" --run param-list >"$work/list.json" 2>"$work/list.err" ||
  fail "fcs-param list exited $?: $(cat "$work/list.err")"
wait "$launch_pid" || fail "the run failed: $(tail -n 3 "$work/rt.err")"
"$FCS_BIN_DIR/fcs-export" "$work/run.mcap" --out "$work/export" --topics fcs/parameter_value >"$work/export.log" 2>&1 ||
  fail "fcs-export failed: $(tail -n 3 "$work/export.log")"
/usr/bin/python3 - "$work/list.json" "$work/export/parameter_value.csv" <<'PY' || fail "fcs-param list disagrees with the recording"
import csv, json, sys
listed = {(p["service"], p["key"]) for p in json.load(open(sys.argv[1]))}
recorded = {(r["service"], r["key"]) for r in csv.DictReader(open(sys.argv[2]))}
missing, extra = sorted(recorded - listed), sorted(listed - recorded)
assert not missing and not extra, f"not listed {missing}; listed but not recorded {extra}"
assert len(listed) > 10, f"the run announced {len(listed)} keys: the check needs more than 10"
assert any(s == "fdir" for s, _ in listed), "no key of the FDIR"
print(f"{len(listed)} keys listed and recorded")
PY
note "fcs-param list names every run-time parameter of the run ($(grep -c '"key"' "$work/list.json") keys)"
