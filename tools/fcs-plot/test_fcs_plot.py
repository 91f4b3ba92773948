#!/usr/bin/python3
"""Tests for fcs-plot: run it as a subprocess on synthetic traces in a temp dir."""

import json
import math
import os
import stat
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
FCS_PLOT = os.path.join(HERE, "fcs-plot")
PYTHON = "/usr/bin/python3"

SURFACES = ["left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"]
COLUMNS = (
    ["step", "t_s", "alpha_rad", "beta_rad", "p_rad_s", "q_rad_s", "r_rad_s",
     "alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s",
     "v_roll_rad_s2", "v_pitch_rad_s2", "v_yaw_rad_s2"]
    + ["u_%s_rad" % s for s in SURFACES]
    + ["gamma_%s_rad" % s for s in SURFACES]
)
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
OUTPUTS = ["states.png", "states.svg", "surfaces.png", "surfaces.svg"]


def synthetic_row(k, dt, lag):
    """A plausible paper-like run: references per SPEC A10, states following with a lag."""
    t = k * dt
    deg = math.pi / 180.0
    a_ref = 5 * deg if 7 <= t < 13 else 0.0
    p_ref = 10 * deg if 6 <= t < 16 else 0.0
    f = 1 - math.exp(-((t % 6) + 0.01) / lag)
    row = {
        "step": k, "t_s": t,
        "alpha_rad": a_ref * f, "beta_rad": 0.2 * deg * math.sin(t), "p_rad_s": p_ref * f,
        "q_rad_s": 0.0, "r_rad_s": 0.0,
        "alpha_ref_rad": a_ref, "beta_ref_rad": 0.0, "p_ref_rad_s": p_ref,
        "v_roll_rad_s2": 0.1, "v_pitch_rad_s2": -0.1, "v_yaw_rad_s2": 0.0,
    }
    for i, s in enumerate(SURFACES):
        u = (i + 1) * deg * math.sin(0.5 * t + i)
        row["u_%s_rad" % s] = u
        row["gamma_%s_rad" % s] = 1.12 * u
    return row


def write_trace(path, n=400, dt=0.05, lag=0.5, columns=COLUMNS, mutate=None):
    """Writes a trace.csv with the given column order; mutate(k, cells) may edit a row."""
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for k in range(n):
            row = synthetic_row(k, dt, lag)
            cells = ["%.17g" % row[c] for c in columns]
            if mutate:
                cells = mutate(k, cells)
            f.write(",".join(cells) + "\n")


def make_run_dir(root, name, scenario=None, **kw):
    d = os.path.join(root, name)
    os.makedirs(d)
    write_trace(os.path.join(d, "trace.csv"), **kw)
    if scenario is not None:
        with open(os.path.join(d, "metrics.json"), "w") as f:
            json.dump({"scenario": scenario, "steps": 400, "bounded": True}, f)
    return d


def run_plot(*args, env=None):
    return subprocess.run([PYTHON, FCS_PLOT] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, env=env, timeout=300)


class FcsPlotTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="test-fcs-plot-")
        self.tmp = self._tmp.name
        self.out = os.path.join(self.tmp, "figs")

    def tearDown(self):
        self._tmp.cleanup()

    def assert_valid_outputs(self, out, names=OUTPUTS):
        for name in names:
            path = os.path.join(out, name)
            self.assertTrue(os.path.isfile(path), "missing output %s" % path)
            self.assertGreater(os.path.getsize(path), 1000, path)
            if name.endswith(".png"):
                with open(path, "rb") as f:
                    self.assertEqual(f.read(8), PNG_MAGIC, path)
            else:
                root = ET.parse(path).getroot()
                self.assertTrue(root.tag.endswith("svg"), "%s root is %s" % (path, root.tag))

    def svg_text(self, name):
        with open(os.path.join(self.out, name)) as f:
            return f.read()

    def assert_bad_input(self, proc, *fragments):
        self.assertEqual(proc.returncode, 2, "stdout=%s stderr=%s" % (proc.stdout, proc.stderr))
        for frag in fragments:
            self.assertIn(frag, proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)

    # -- good input --------------------------------------------------------------------------

    def test_single_run_directory(self):
        d = make_run_dir(self.tmp, "run_a", scenario="paper-deadzone")
        proc = run_plot(d, "--out", self.out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_valid_outputs(self.out)
        # Label from metrics.json's "scenario", not the directory name.
        self.assertIn("paper-deadzone", self.svg_text("states.svg"))
        self.assertNotIn("run_a", self.svg_text("states.svg"))

    def test_overlay_labels_title_prefix_and_column_order(self):
        a = make_run_dir(self.tmp, "adaptive", scenario="paper-backlash")
        # A trace.csv path whose columns are in another order: read by name, not position.
        b_dir = os.path.join(self.tmp, "baseline_dir")
        os.makedirs(b_dir)
        b = os.path.join(b_dir, "trace.csv")
        write_trace(b, lag=2.0, columns=list(reversed(COLUMNS)))
        proc = run_plot(a, b, "--out", self.out, "--label", "adaptive NN",
                        "--label", "conventional", "--title", "Backlash test", "--prefix", "bl")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_valid_outputs(self.out, ["bl-" + n for n in OUTPUTS])
        for name in ("bl-states.svg", "bl-surfaces.svg"):
            text = self.svg_text(name)
            self.assertIn("adaptive NN", text)
            self.assertIn("conventional", text)
            self.assertIn("Backlash test", text)

    def test_only_one_figure_with_colours(self):
        a = make_run_dir(self.tmp, "a")
        b = make_run_dir(self.tmp, "b")
        proc = run_plot(a, b, "--out", self.out, "--only", "surfaces",
                        "--color", "C2", "--color", "#123456")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_valid_outputs(self.out, ["surfaces.png", "surfaces.svg"])
        self.assertFalse(os.path.exists(os.path.join(self.out, "states.png")))
        self.assertIn("#123456", self.svg_text("surfaces.svg"))

    def test_bad_colour(self):
        d = make_run_dir(self.tmp, "run_d")
        self.assert_bad_input(run_plot(d, "--out", self.out, "--color", "notacolour"),
                              "'notacolour' is not a matplotlib colour")

    def test_label_falls_back_to_directory_name(self):
        d = make_run_dir(self.tmp, "my_run_dir")  # no metrics.json
        proc = run_plot(d, "--out", self.out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("my_run_dir", self.svg_text("states.svg"))

    def test_mcap_via_fcs_export_on_path(self):
        # A stand-in fcs-export that writes a trace.csv into --out.
        bindir = os.path.join(self.tmp, "bin")
        os.makedirs(bindir)
        src = os.path.join(self.tmp, "src_trace.csv")
        write_trace(src)
        exporter = os.path.join(bindir, "fcs-export")
        with open(exporter, "w") as f:
            f.write("#!/bin/sh\n# usage: fcs-export FILE --out DIR\ncp '%s' \"$3/trace.csv\"\n" % src)
        os.chmod(exporter, os.stat(exporter).st_mode | stat.S_IXUSR)
        mcap = os.path.join(self.tmp, "flight42.mcap")
        open(mcap, "wb").close()
        env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
        proc = run_plot(mcap, "--out", self.out, env=env)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_valid_outputs(self.out)
        self.assertIn("flight42", self.svg_text("states.svg"))

    # -- bad input ---------------------------------------------------------------------------

    def test_missing_file(self):
        missing = os.path.join(self.tmp, "nope", "trace.csv")
        self.assert_bad_input(run_plot(missing, "--out", self.out), missing, "no such file")

    def test_directory_without_trace(self):
        d = os.path.join(self.tmp, "emptydir")
        os.makedirs(d)
        self.assert_bad_input(run_plot(d, "--out", self.out), d, "no trace.csv")

    def test_missing_column(self):
        path = os.path.join(self.tmp, "trace.csv")
        write_trace(path, columns=[c for c in COLUMNS if c != "gamma_pitch_flap_rad"])
        self.assert_bad_input(run_plot(path, "--out", self.out), path,
                              "missing column 'gamma_pitch_flap_rad'")

    def test_non_numeric_value(self):
        path = os.path.join(self.tmp, "trace.csv")
        col = COLUMNS.index("beta_rad")

        def mutate(k, cells):
            if k == 9:
                cells[col] = "oops"
            return cells
        write_trace(path, mutate=mutate)
        # Row k=9 is line 11 (line 1 is the header).
        self.assert_bad_input(run_plot(path, "--out", self.out), path, "line 11",
                              "column 'beta_rad'", "'oops'")

    def test_wrong_field_count(self):
        path = os.path.join(self.tmp, "trace.csv")
        write_trace(path, mutate=lambda k, cells: cells[:-1] if k == 3 else cells)
        self.assert_bad_input(run_plot(path, "--out", self.out), path, "line 5 has 22 fields")

    def test_empty_trace_header_only(self):
        path = os.path.join(self.tmp, "trace.csv")
        write_trace(path, n=0)
        self.assert_bad_input(run_plot(path, "--out", self.out), path, "empty trace")

    def test_empty_file(self):
        path = os.path.join(self.tmp, "trace.csv")
        open(path, "w").close()
        self.assert_bad_input(run_plot(path, "--out", self.out), path, "empty file")

    def test_bad_metrics_json(self):
        d = make_run_dir(self.tmp, "run_b")
        with open(os.path.join(d, "metrics.json"), "w") as f:
            f.write("{not json")
        self.assert_bad_input(run_plot(d, "--out", self.out),
                              os.path.join(d, "metrics.json"), "not valid JSON")

    def test_label_count_mismatch(self):
        d = make_run_dir(self.tmp, "run_c")
        self.assert_bad_input(run_plot(d, "--out", self.out, "--label", "a", "--label", "b"),
                              "2 --label for 1 runs")

    def test_mcap_without_fcs_export(self):
        mcap = os.path.join(self.tmp, "rec.mcap")
        open(mcap, "wb").close()
        env = dict(os.environ, PATH="/nonexistent-bin")
        if os.path.exists(os.path.join(HERE, "fcs-export")):
            self.skipTest("an fcs-export sits next to fcs-plot")
        proc = run_plot(mcap, "--out", self.out, env=env)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("fcs-export", proc.stderr)
        self.assertIn("not found", proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[1:], verbosity=2)
