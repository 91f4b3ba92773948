#!/usr/bin/env python3
"""Compares what fcs-cyclone-observer decoded (OBS_DIR/<topic>.csv) with the run's trace.csv.

  check_observed.py [--joined] OBS_DIR TRACE_CSV

Every loop topic must hold each step of the run exactly once (none lost, none twice) -- with
--joined (a reader that joined a running run), each step from the first it received to the run's
last --, and every
value the trace records must be the one Cyclone decoded, exactly (both sides print doubles so that
they read back to the same bits): x from fcs/aircraft_state; r from fcs/reference; v from
fcs/virtual_command; u from fcs/surface_command; gamma and the lineage r, v, u from
fcs/surface_state; t_s from each topic's sim_time_s. fcs/service_status must show every service
FINISHED, fcs/surface_health every surface. Exit 0 when all hold, 1 naming the first difference.
"""
import csv
import sys

SERVICES = ["plant", "guidance", "controller", "allocator", "actuator_bank"]
SURFACES = ["left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"]
STATE = ["alpha_rad", "beta_rad", "p_rad_s", "q_rad_s", "r_rad_s"]
REFS = ["alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"]
AXES = ["v_roll_rad_s2", "v_pitch_rad_s2", "v_yaw_rad_s2"]
U = ["u_%s_rad" % s for s in SURFACES]
GAMMA = ["gamma_%s_rad" % s for s in SURFACES]
SERVICE_FINISHED = 4  # fcs::msg::ServiceState

# topic file -> [(observed column, trace column)]
CHECKS = {
    "aircraft_state": [("sim_time_s", "t_s")] + [("x%d" % i, c) for i, c in enumerate(STATE)],
    "reference": [("sim_time_s", "t_s")] + [("r%d" % i, c) for i, c in enumerate(REFS)],
    "virtual_command": [("sim_time_s", "t_s")] + [("v%d" % i, c) for i, c in enumerate(AXES)]
    + [("r%d" % i, c) for i, c in enumerate(REFS)],
    "surface_command": [("sim_time_s", "t_s")] + [("u%d" % i, c) for i, c in enumerate(U)]
    + [("r%d" % i, c) for i, c in enumerate(REFS)] + [("v%d" % i, c) for i, c in enumerate(AXES)],
    "surface_state": [("sim_time_s", "t_s")] + [("gamma%d" % i, c) for i, c in enumerate(GAMMA)]
    + [("r%d" % i, c) for i, c in enumerate(REFS)] + [("v%d" % i, c) for i, c in enumerate(AXES)]
    + [("u%d" % i, c) for i, c in enumerate(U)],
}


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fail(why):
    print("check_observed: FAIL: " + why, file=sys.stderr)
    sys.exit(1)


def main():
    args = sys.argv[1:]
    joined = args[:1] == ["--joined"]
    if joined:
        args = args[1:]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    obs_dir, trace_path = args
    trace = rows(trace_path)
    steps = len(trace)
    if steps == 0:
        fail(trace_path + ": no rows")
    for k, row in enumerate(trace):
        if int(row["step"]) != k:
            fail("%s: row %d is step %s" % (trace_path, k, row["step"]))

    compared = 0
    for topic, pairs in CHECKS.items():
        observed = rows("%s/%s.csv" % (obs_dir, topic))
        by_step = {}
        for r in observed:
            k = int(r["step"])
            if k in by_step:
                fail("fcs/%s: step %d arrived twice" % (topic, k))
            by_step[k] = r
        extra = sorted(k for k in by_step if not 0 <= k < steps)
        if extra:
            fail("fcs/%s: steps outside the run: %s" % (topic, extra[:5]))
        if joined and not by_step:
            fail("fcs/%s: no sample arrived" % topic)
        first = min(by_step) if joined else 0
        missing = [k for k in range(first, steps) if k not in by_step]
        if missing:
            fail("fcs/%s: %d of steps %d..%d never arrived (first: %d)"
                 % (topic, len(missing), first, steps - 1, missing[0]))
        for k in range(first, steps):
            for obs_col, trace_col in pairs:
                got, want = float(by_step[k][obs_col]), float(trace[k][trace_col])
                if got != want:
                    fail("fcs/%s step %d: %s = %r decoded by Cyclone, trace.csv %s = %r"
                         % (topic, k, obs_col, got, trace_col, want))
                compared += 1
        print("fcs/%s: steps %d..%d, each once, equal to trace.csv" % (topic, first, steps - 1))

    finished = {r["service"] for r in rows(obs_dir + "/service_status.csv") if int(r["state"]) == SERVICE_FINISHED}
    if finished != set(SERVICES):
        fail("fcs/service_status: FINISHED seen for %s, expected all of %s" % (sorted(finished), SERVICES))
    print("fcs/service_status: all five services FINISHED")
    surfaces = {r["surface"] for r in rows(obs_dir + "/surface_health.csv")}
    if surfaces != set(SURFACES):
        fail("fcs/surface_health: surfaces %s, expected %s" % (sorted(surfaces), SURFACES))
    print("fcs/surface_health: all five surfaces")
    print("check_observed: %d values equal over %d steps" % (compared, steps))


if __name__ == "__main__":
    main()
