#!/usr/bin/python3
"""Plot of an fcs-bench-loop run: the realtime loop's latency distribution (every step, from
the plant's RUN_DIR/realtime/loop_latency.csv) against the ping-pong round-trip distribution (every
RTT, from RUN_DIR/pingpong-rtt.csv), with the loop's p50/p99/max and the floor from the JSON.
Run with /usr/bin/python3 (matplotlib):
  /usr/bin/python3 bench/loop/plot_performance.py RUN.json RUN_DIR docs/figures/performance-latency.png
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after matplotlib.use)
import numpy as np  # noqa: E402

run = json.load(open(sys.argv[1]))
rtt = {"paced": [], "flat_out": []}
with open(sys.argv[2] + "/pingpong-rtt.csv") as f:
    for row in csv.DictReader(f):
        rtt[row["phase"]].append(float(row["rtt_us"]))

loop = []
with open(sys.argv[2] + "/realtime/loop_latency.csv") as f:
    loop = [float(row["latency_us"]) for row in csv.DictReader(f)]

fig, ax = plt.subplots(figsize=(8, 4.2), dpi=90)
top = max(max(max(v) for v in rtt.values()), max(loop))
bins = np.logspace(np.log10(50), np.log10(top * 1.1), 80)
ax.hist(loop, bins=bins, histtype="stepfilled", alpha=0.35, color="C3", label=f"5-service loop latency (n={len(loop)})")
for name, label in (("paced", "ping-pong RTT, paced 1 kHz"), ("flat_out", "ping-pong RTT, flat out")):
    ax.hist(rtt[name], bins=bins, histtype="step", linewidth=1.4, label=f"{label} (n={len(rtt[name])})")
lat = run["realtime"]["loop_latency_us"]
for key, style in (("p50", "-"), ("p99", "--"), ("max", ":")):
    if lat[key] is not None:
        ax.axvline(lat[key], color="C3", linestyle=style, label=f"5-service loop latency {key} = {lat[key]:.0f} us")
p50 = run.get("floor_paced_p50_us", run["pingpong"]["paced_1khz"]["p50_us"])
ax.axvline(2 * p50, color="k", linewidth=0.8, label=f"2 x paced RTT p50 = {2 * p50:.0f} us (floor for the loop)")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("microseconds")
ax.set_ylabel("samples per bin")
ax.set_title(f"Fast DDS floor vs the 1 kHz loop (latency_ratio {run['latency_ratio']:.2f}, "
             f"load avg {run['machine']['load_avg_1min_at_end']:.0f} on {run['machine']['cpus']} CPUs)", fontsize=10)
ax.legend(fontsize=7.5, loc="upper right")
fig.tight_layout()
fig.savefig(sys.argv[3])
