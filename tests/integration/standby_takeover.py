#!/usr/bin/python3
"""The hot-standby run's numbers (test_standby_controller.sh) and, with --plot, its figure.

usage: standby_takeover.py --probe probe.csv --trace trace.csv --sim-trace sim/trace.csv
                           --primary-log controller.log --standby-log controller_standby.log
                           --deadline-ms D [--plot FILE.png]
Prints one `name value` line per measurement (bash reads them). Everything is measured from the
run's own data: the command probe's arrivals (the allocator's QoS), the plant's trace.csv, fcs-sim's
trace of the same scenario (the ideal loop, no delay and no kill) and both controllers' weight logs.
"""
import argparse
import csv
import math
import re
import sys

DEG = 180.0 / math.pi
WINDOW_S = 1.0  # the span before and after the kill in which command gaps and tracking are measured


def read_probe(path):
    rows = {"fcs/virtual_command": [], "fcs/surface_command": []}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[r["topic"]].append(
                (int(r["received_ns"]), int(r["step"]), r["writer"], float(r["weight_norm"])))
    for v in rows.values():
        v.sort()
    return rows


def read_trace(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def read_weights(path):
    pat = re.compile(r": step (\d+) weight_norm (\S+) v (\S+) (\S+) (\S+)")
    out = {}
    with open(path) as f:
        for line in f:
            m = pat.search(line)
            if m:
                out[int(m.group(1))] = (float(m.group(2)), [float(m.group(i)) for i in (3, 4, 5)])
    return out


def largest_gap_ms(times_ns, t0_ns, t1_ns):
    ts = [t for t in times_ns if t0_ns <= t <= t1_ns]
    if len(ts) < 2:
        return float("inf"), None
    gaps = [(b - a, a) for a, b in zip(ts, ts[1:])]
    g, at = max(gaps)
    return g / 1e6, at


def tracking_errors(trace, t0, t1):
    """max |alpha - alpha_ref| (deg), |beta - beta_ref| (deg), |p - p_ref| (deg/s) over [t0, t1]."""
    w = [r for r in trace if t0 <= r["t_s"] <= t1]
    return (max(abs(r["alpha_rad"] - r["alpha_ref_rad"]) for r in w) * DEG,
            max(abs(r["beta_rad"] - r["beta_ref_rad"]) for r in w) * DEG,
            max(abs(r["p_rad_s"] - r["p_ref_rad_s"]) for r in w) * DEG)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--probe", "--trace", "--sim-trace", "--primary-log", "--standby-log"):
        ap.add_argument(a, required=True)
    ap.add_argument("--deadline-ms", type=float, required=True)
    ap.add_argument("--step-s", type=float, required=True)
    ap.add_argument("--plot")
    o = ap.parse_args()

    probe = read_probe(o.probe)
    v = probe["fcs/virtual_command"]
    u = probe["fcs/surface_command"]
    primary = [r for r in v if r[2] == "controller"]
    standby = [r for r in v if r[2] == "controller_standby"]
    print("virtual_commands", len(v))
    print("from_primary", len(primary))
    print("from_standby", len(standby))
    if not primary or not standby:
        print("takeover 0")
        return 0
    last_primary = primary[-1]
    after = [r for r in standby if r[0] > last_primary[0]]
    if not after:
        print("takeover 0")
        return 0
    first_standby = after[0]
    # After the first standby sample, none from the primary (it is dead), and the standby's only.
    print("primary_after_takeover", sum(1 for r in primary if r[0] > first_standby[0]))
    print("standby_before_kill", sum(1 for r in standby if r[0] < last_primary[0]))
    kill_ns = last_primary[0]
    # The largest gap between consecutive commands the allocator took, in the second before and
    # the second after the primary's last sample (the takeover is inside).
    around = (kill_ns - int(WINDOW_S * 1e9), kill_ns + int(WINDOW_S * 1e9))
    gv, gv_at = largest_gap_ms([r[0] for r in v], *around)
    gu, _ = largest_gap_ms([r[0] for r in u], *around)
    # The allocator's output across the takeover: from its last surface command at or before the
    # primary's last virtual command to its first one after the standby's first.
    ut = [r[0] for r in u]
    before = [t for t in ut if t <= last_primary[0]]
    after_u = [t for t in ut if t >= first_standby[0]]
    if before and after_u:
        span = [t for t in ut if before[-1] <= t <= after_u[0]]
        u_takeover = max(b - a for a, b in zip(span, span[1:])) / 1e6 if len(span) > 1 else 0.0
    else:
        u_takeover = float("inf")
    print("takeover_gap_surface_command_ms", u_takeover)
    pre = (kill_ns - int(WINDOW_S * 1e9), kill_ns)
    post = (first_standby[0], first_standby[0] + int(WINDOW_S * 1e9))
    print("max_gap_before_kill_ms", largest_gap_ms([r[0] for r in v], *pre)[0])
    print("max_gap_after_takeover_ms", largest_gap_ms([r[0] for r in v], *post)[0])
    print("takeover 1")
    print("kill_step", last_primary[1])
    print("takeover_step", first_standby[1])
    print("takeover_gap_ms", (first_standby[0] - last_primary[0]) / 1e6)
    print("max_gap_virtual_command_ms", gv)
    print("max_gap_at_takeover", 1 if gv_at == last_primary[0] else 0)
    print("max_gap_surface_command_ms", gu)
    # The weights as the allocator saw them across the takeover: no jump beyond adaptation.
    print("weight_norm_jump_rel", abs(first_standby[3] - last_primary[3]) / max(last_primary[3], 1e-12))

    # Tracking over the second after the kill, against fcs-sim's (ideal) loop over the same second.
    t_kill = last_primary[1] * o.step_s
    trace = read_trace(o.trace)
    sim = read_trace(o.sim_trace)
    ea, eb, ep = tracking_errors(trace, t_kill, t_kill + WINDOW_S)
    sa, sb, sp = tracking_errors(sim, t_kill, t_kill + WINDOW_S)
    ba, bb, bp = tracking_errors(trace, t_kill - WINDOW_S, t_kill)
    print("t_kill_s", t_kill)
    print("after_kill_max_alpha_err_deg", ea)
    print("after_kill_max_beta_err_deg", eb)
    print("after_kill_max_p_err_deg_s", ep)
    print("sim_max_alpha_err_deg", sa)
    print("sim_max_beta_err_deg", sb)
    print("sim_max_p_err_deg_s", sp)
    print("before_kill_max_alpha_err_deg", ba)
    print("before_kill_max_beta_err_deg", bb)
    print("before_kill_max_p_err_deg_s", bp)

    # The shadow: both instances' weights at the steps both logged while both ran.
    wp = read_weights(o.primary_log)
    ws = read_weights(o.standby_log)
    common = sorted(k for k in wp if k in ws and k <= last_primary[1])
    print("weight_steps_compared", len(common))
    worst_rel = 0.0
    worst_v = 0.0
    for k in common:
        worst_rel = max(worst_rel, abs(wp[k][0] - ws[k][0]) / max(wp[k][0], 1e-12))
        worst_v = max(worst_v, max(abs(a - b) for a, b in zip(wp[k][1], ws[k][1])))
    print("weight_norm_max_rel_diff", worst_rel)
    print("v_max_abs_diff_rad_s2", worst_v)
    print("weight_norm_at_kill", wp[common[-1]][0] if common else 0.0)

    if o.plot:
        plot(o, v, u, trace, sim, wp, ws, last_primary, first_standby, t_kill)
    return 0


def plot(o, v, u, trace, sim, wp, ws, last_primary, first_standby, t_kill):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kill_ns = last_primary[0]
    fig, ax = plt.subplots(4, 1, figsize=(9, 11))
    # 1: gaps between consecutive commands (the allocator's view) around the kill.
    for topic_rows, name, colour in ((v, "virtual_command (probe, allocator QoS)", None),):
        for who, c in (("controller", "tab:blue"), ("controller_standby", "tab:orange")):
            xs, ys = [], []
            for a, b in zip(topic_rows, topic_rows[1:]):
                if b[2] != who or abs(b[0] - kill_ns) > 0.3e9:
                    continue
                xs.append((b[0] - kill_ns) / 1e6)
                ys.append((b[0] - a[0]) / 1e6)
            ax[0].plot(xs, ys, ".", ms=3, color=c, label="from " + who)
    xs = [(b[0] - kill_ns) / 1e6 for a, b in zip(u, u[1:]) if abs(b[0] - kill_ns) <= 0.3e9]
    ys = [(b[0] - a[0]) / 1e6 for a, b in zip(u, u[1:]) if abs(b[0] - kill_ns) <= 0.3e9]
    ax[0].plot(xs, ys, "x", ms=3, color="tab:green", alpha=0.5, label="surface_command (allocator output)")
    ax[0].axhline(o.deadline_ms, color="red", ls="--", lw=1, label="deadline %.0f ms" % o.deadline_ms)
    ax[0].axvline(0, color="k", lw=0.8)
    ax[0].set_xlabel("wall time from the primary's last command (ms); SIGKILL just before 0")
    ax[0].set_ylabel("gap since previous (ms)")
    ax[0].set_title("Hot standby: SIGKILL of the primary controller (test_standby_controller.sh)")
    ax[0].legend(fontsize=7, loc="upper left")
    # 2, 3: tracking, realtime run with the kill vs fcs-sim.
    w0, w1 = t_kill - 1.5, t_kill + 1.5
    tr = [r for r in trace if w0 <= r["t_s"] <= w1]
    sm = [r for r in sim if w0 <= r["t_s"] <= w1]
    for a, key, ref, unit in ((ax[1], "alpha_rad", "alpha_ref_rad", "alpha (deg)"),
                              (ax[2], "p_rad_s", "p_ref_rad_s", "p (deg/s)")):
        a.plot([r["t_s"] for r in tr], [r[key] * DEG for r in tr], label="realtime, primary killed")
        a.plot([r["t_s"] for r in sm], [r[key] * DEG for r in sm], "--", lw=1, label="fcs-sim (no kill)")
        a.plot([r["t_s"] for r in tr], [r[ref] * DEG for r in tr], ":", color="k", lw=1, label="reference")
        a.axvline(t_kill, color="red", lw=0.8, label="kill (t = %.3f s)" % t_kill)
        a.axvspan(t_kill, t_kill + WINDOW_S, color="red", alpha=0.07)
        a.set_ylabel(unit)
        a.legend(fontsize=7, loc="best")
    ax[2].set_xlabel("sim time (s)")
    # 4: the two instances' weight norms (logged by each) and what the allocator took.
    ks = sorted(wp)
    ax[3].plot([k * o.step_s for k in ks], [wp[k][0] for k in ks], "o", ms=4, mfc="none", label="primary (its log)")
    ks = sorted(ws)
    ax[3].plot([k * o.step_s for k in ks], [ws[k][0] for k in ks], "+", ms=5, label="standby (its log)")
    ax[3].plot([r[1] * o.step_s for r in v], [r[3] for r in v], lw=0.8, color="gray", label="taken by the allocator")
    ax[3].axvline(t_kill, color="red", lw=0.8)
    ax[3].set_xlabel("sim time (s)")
    ax[3].set_ylabel("||W_hat||_F")
    ax[3].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(o.plot, dpi=110)
    print("plot", o.plot)


if __name__ == "__main__":
    sys.exit(main())
