#!/usr/bin/python3
"""compare_metrics.py RUNS_CSV RUN VARIANT METRICS_JSON: every metric of metrics.json (fcs-sim's, or a
rerun's) equals the run's row of runs.csv, as doubles, and the row has no error. Exits 1 naming the
first that differs."""
import csv
import json
import sys

runs_csv, run, variant, metrics_json = sys.argv[1:5]
row = [r for r in csv.DictReader(open(runs_csv)) if r["run"] == run][0]


def leaves(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from leaves(v, prefix + k + ".")
        elif k != "scenario":
            yield prefix + k, v


n = 0
for key, value in leaves(json.load(open(metrics_json))):
    cell = row[variant + "." + key]
    if isinstance(value, bool):
        ok = cell == ("true" if value else "false")
    elif value is None:
        ok = cell in ("nan", "-nan", "inf", "-inf")
    else:
        ok = float(cell) == float(value)
    if not ok:
        sys.exit("%s run %s %s.%s: runs.csv %s, metrics.json %s" % (runs_csv, run, variant, key, cell, value))
    n += 1
if row[variant + ".error"] or n != 20:
    sys.exit("run %s %s: error '%s', %d metrics compared" % (run, variant, row[variant + ".error"], n))
