#!/usr/bin/env python3
"""Tests scripts/plot_run.py and scripts/report.py (`furrow plot` and
`furrow report` on a run directory, and `furrow report` on a study).

Run by ctest (scripts.plot_run) with the plotting venv's Python
(scripts/setup_plot_env.sh). The fixture generator below writes run
directories in the format `furrow run --out DIR` writes (trace.csv with
its columns looked up by name, summary.json, route.csv, columns.json,
coverage.json, feeding.csv, scene.json): a full EKF feeding run with every
file, an open-loop run with only trace.csv, and malformed variants. The
scripts run as subprocesses on them; the helpers (counter increases, the
worst point, covariance ellipses, the coverage image's downsampling) are
unit-tested by importing the module.
"""
import base64
import csv
import html.parser
import importlib.util
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.normpath(os.path.join(HERE, "..", "..", "scripts"))
PLOT_RUN = os.path.join(SCRIPTS, "plot_run.py")
REPORT = os.path.join(SCRIPTS, "report.py")


def load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


plot_run = load("plot_run", PLOT_RUN)
study_fixtures = load("plot_study_test", os.path.join(HERE, "plot_study_test.py"))

# --------------------------------------------------------------------------
# Fixture generator

BASE_COLUMNS = ["t", "x", "y", "yaw", "speed", "steer", "xte", "speed_cmd", "steer_cmd",
                "distance", "segment", "lateral_speed", "yaw_rate", "roll", "mass", "payload",
                "rear_left_wheel_angle", "rear_right_wheel_angle", "rear_left_radius",
                "rear_right_radius"]
EKF_COLUMNS = ["est_x", "est_y", "est_yaw", "est_var_x", "est_var_y", "est_var_yaw",
               "est_cov_xy", "radius_used", "radius_sigma", "radius_passes",
               "landmark_updates", "wall_updates", "tag_updates", "gnss_updates", "rejected"]
FEEDING_COLUMNS = ["feeding_phase", "feeding_target"]

N = 300          # samples, 0.1 s apart
DT = 0.1
WORST_K = 217    # the sample of the largest |xte|
WORST_XTE = -0.31
# The instants at which each EKF counter increases in the fixture.
LANDMARK_AT = list(range(5, N, 10))
WALL_AT = list(range(7, N, 25))
TAG_AT = [40, 80, 120, 160, 200, 240]
REJECTED_AT = [55, 230]
PASSES_AT = [40, 120, 200]
# Coverage: an 8 x 3 m field of 5 cm cells.
COVER_NX, COVER_NY, COVER_CELL = 160, 60, 0.05


def fmt(v):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)
    return str(v)


def route_point(s):
    """A 10 m straight along +x, a left quarter circle of radius 3 m, a
    straight along +y: (x, y, heading, segment) at arc length s."""
    if s <= 10.0:
        return s, 0.0, 0.0, 0
    a = (s - 10.0) / 3.0
    if a <= math.pi / 2:
        return 10.0 + 3.0 * math.sin(a), 3.0 - 3.0 * math.cos(a), a, 1
    return 13.0, 3.0 + (s - 10.0 - 1.5 * math.pi), math.pi / 2, 2


def write_run(d, ekf=True, feeding=True, extras=True, columns=None):
    """A run directory; `columns` (a list) limits trace.csv to those."""
    os.makedirs(d, exist_ok=True)
    header = list(BASE_COLUMNS) + ["contacts", "clearance"]
    if ekf:
        header += EKF_COLUMNS
    if feeding:
        header += FEEDING_COLUMNS
    if columns is not None:
        header = [c for c in header if c in columns]
    rows = []
    counters = {"landmark_updates": 0, "wall_updates": 0, "tag_updates": 0,
                "gnss_updates": 0, "rejected": 0, "radius_passes": 0}
    var = 0.01
    for k in range(N):
        t = k * DT
        s = 0.08 * t * (1 + t / 60)
        x, y, h, seg = route_point(s)
        xte = 0.05 * math.sin(t / 3.0)
        if k == WORST_K:
            xte = WORST_XTE
        # Offset to the left of the route by xte.
        x -= xte * math.sin(h)
        y += xte * math.cos(h)
        for name, at in (("landmark_updates", LANDMARK_AT), ("wall_updates", WALL_AT),
                         ("tag_updates", TAG_AT), ("rejected", REJECTED_AT),
                         ("radius_passes", PASSES_AT)):
            if k in at:
                counters[name] += 1
        var = 0.002 if k in LANDMARK_AT else var * 1.05
        payload = 600.0 - 1.5 * t
        true_r = 0.196 + 0.004 * (600.0 - payload) / 450.0
        used = 0.1984 if counters["radius_passes"] == 0 else true_r + 0.0004 / counters[
            "radius_passes"]
        sigma = 0.002 / (1 + counters["radius_passes"])
        phase = "approach" if t < 5 else "feeding" if t < 25 else "done"
        value = {
            "t": t, "x": x, "y": y, "yaw": h, "speed": 0.1 + 0.001 * k, "steer": 0.1 * seg,
            "xte": xte, "speed_cmd": 0.25, "steer_cmd": 0.1 * seg + 0.01, "distance": s,
            "segment": seg, "lateral_speed": 0.0, "yaw_rate": 0.0,
            "roll": 0.001 * math.sin(t), "mass": 359.0 + payload, "payload": payload,
            "rear_left_wheel_angle": s / 0.2, "rear_right_wheel_angle": s / 0.2,
            "rear_left_radius": true_r - 1e-5, "rear_right_radius": true_r + 1e-5,
            "contacts": 0, "clearance": 0.2,
            "est_x": x + 0.02 * math.cos(t), "est_y": y + 0.02 * math.sin(t),
            "est_yaw": h, "est_var_x": var, "est_var_y": var / 2, "est_var_yaw": 1e-4,
            "est_cov_xy": var / 4, "radius_used": used, "radius_sigma": sigma,
            "feeding_phase": phase, "feeding_target": min(k // 30, 9),
        }
        value.update(counters)
        rows.append([fmt(value[c]) for c in header])
    with open(os.path.join(d, "trace.csv"), "w", newline="") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(row) + "\n")
    summary = {
        "status": "ok", "end_reason": "controllers_done", "message": "",
        "scenario": "synthetic_feeding", "vehicle": "mink_feeder", "model": "four_wheel",
        "controller": "ekf_heading_error" if ekf else "playback", "sim_time_s": N * DT,
        "xte_max_m": abs(WORST_XTE),
        "xte_per_segment": [{"segment": i, "samples": 100, "xte_max_m": 0.05 * (i + 1)}
                            for i in range(3)],
        "final_pose": {"x_m": 13.0, "y_m": 5.0, "yaw_rad": 1.57},
        "localization": {"landmark_updates": len(LANDMARK_AT), "wall_updates": len(WALL_AT),
                         "tag_updates": len(TAG_AT), "rejected": len(REJECTED_AT),
                         "nested": {"deep_value_marker": 42}},
        "warnings": [],
        "placement_error_m": [0.001 * i for i in range(10)],
        "first_contact_t_s": None,
    }
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    if not extras:
        return d
    with open(os.path.join(d, "route.csv"), "w") as f:
        f.write("s_m,x_m,y_m,heading_rad,segment\n")
        for i in range(101):
            s = 0.2 * i
            x, y, h, seg = route_point(s)
            f.write(f"{s!r},{x!r},{y!r},{h!r},{seg}\n")
    with open(os.path.join(d, "columns.json"), "w") as f:
        json.dump({"trace.csv": {"t": {"unit": "s", "meaning": "simulated time"},
                                 "xte": {"unit": "m", "meaning": "cross-track error"}},
                   "feeding.csv": {"error_m": {"unit": "m", "meaning": "landed - target"}}},
                  f)
    write_coverage(os.path.join(d, "coverage.json"))
    write_feeding(os.path.join(d, "feeding.csv"))
    study_fixtures.write_scene(d, 0)
    os.replace(os.path.join(d, "scenes", "candidate_0.json"), os.path.join(d, "scene.json"))
    os.rmdir(os.path.join(d, "scenes"))
    return d


def coverage_cell(i, j):
    """The fixture's coverage: outside the first and last 10 columns, a
    missed 10 x 10 block, an overlapped band, worked elsewhere."""
    if i < 10 or i >= COVER_NX - 10:
        return 0
    if 40 <= i < 50 and 20 <= j < 30:
        return 1
    if 100 <= i < 110:
        return 3
    return 2


def write_coverage(path, rows=None):
    if rows is None:
        rows = ["".join(str(coverage_cell(i, j)) for i in range(COVER_NX))
                for j in range(COVER_NY)]
    c = {"origin_m": [2.0, -1.0], "cell_m": COVER_CELL, "nx": COVER_NX, "ny": COVER_NY,
         "legend": {"0": "outside", "1": "missed", "2": "worked", "3": "overlapped"},
         "rows": rows}
    with open(path, "w") as f:
        json.dump(c, f)


FEEDING_ROWS = 10


def write_feeding(path):
    with open(path, "w") as f:
        f.write("portion,row,target_s_m,landed_s_m,error_m,mass_kg,portion_kg,tolerance_m,"
                "success\n")
        for p in range(FEEDING_ROWS):
            target = 2.0 + 1.0 * p
            err = 0.01 * (p - 4)
            if p == 7:
                f.write(f"{p},{p % 2},{target},nan,nan,0,0.15,0.08,0\n")
                continue
            if p == 9:
                err = 0.12  # outside the tolerance
            ok = int(abs(err) <= 0.08)
            f.write(f"{p},{p % 2},{target},{target + err},{err},0.15,0.15,0.08,{ok}\n")


# --------------------------------------------------------------------------
# Helpers


def png_size(path_or_bytes):
    if isinstance(path_or_bytes, bytes):
        head = path_or_bytes[:24]
    else:
        with open(path_or_bytes, "rb") as f:
            head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        raise AssertionError(f"not a PNG (signature {head[:8]!r})")
    return struct.unpack(">II", head[16:24])


def run_script(script, *args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True,
                          timeout=300)


class ReportParser(html.parser.HTMLParser):
    """The parts of report.html the tests check."""

    def __init__(self):
        super().__init__()
        self.imgs = []
        self.headings = []
        self.tables = 0
        self.depth = 0          # <table> nesting
        self.max_depth = 0
        self.external = []      # src/href that leave the file
        self.scripts = 0
        self.ids = []
        self.text = []
        self._heading = None
        self.rows_in = {}       # table id -> <tr> count
        self._table_ids = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.append(a["id"])
        for key in ("src", "href"):
            v = a.get(key)
            if v is not None and not (v.startswith("data:") or v.startswith("#")):
                self.external.append(v)
        if tag == "img":
            self.imgs.append(a)
        elif tag in ("h1", "h2", "h3"):
            self._heading = [tag, ""]
        elif tag == "table":
            self.tables += 1
            self.depth += 1
            self.max_depth = max(self.max_depth, self.depth)
            self._table_ids.append(a.get("id"))
        elif tag == "tr" and self._table_ids and self._table_ids[-1]:
            tid = self._table_ids[-1]
            self.rows_in[tid] = self.rows_in.get(tid, 0) + 1
        elif tag in ("script", "link", "iframe", "object", "embed"):
            self.scripts += 1

    def handle_endtag(self, tag):
        if tag in ("h1", "h2", "h3") and self._heading:
            self.headings.append(tuple(self._heading))
            self._heading = None
        elif tag == "table":
            self.depth -= 1
            self._table_ids.pop()

    def handle_data(self, data):
        self.text.append(data)
        if self._heading is not None:
            self._heading[1] += data


def parse_report(path):
    p = ReportParser()
    with open(path, encoding="utf-8") as f:
        p.feed(f.read())
    return p


class Case(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="plot_run_test_")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def assert_ok(self, r):
        self.assertEqual(r.returncode, 0,
                         f"exit {r.returncode}\nstdout:\n{r.stdout}\nstderr:\n{r.stderr}")
        self.assertNotIn("Traceback", r.stderr)

    def assert_user_error(self, r, *words):
        self.assertEqual(r.returncode, 2, f"stdout:\n{r.stdout}\nstderr:\n{r.stderr}")
        self.assertNotIn("Traceback", r.stderr)
        for w in words:
            self.assertIn(w, r.stderr)

    def assert_pngs(self, plot_dir, names, r):
        printed = set(r.stdout.split())
        for name in names:
            path = os.path.join(plot_dir, name)
            self.assertTrue(os.path.isfile(path), f"{path} not written; stderr: {r.stderr}")
            w, h = png_size(path)
            self.assertGreater(w, 300, path)
            self.assertGreater(h, 300, path)
            self.assertGreater(os.path.getsize(path), 10000, path)
            self.assertIn(path, printed, f"{path} not printed")


ALL_FIGURES = ["path.png", "time_series.png", "ekf.png", "radius.png", "coverage.png",
               "feeding.png", "scene.png"]


class PlotRunTest(Case):
    def test_every_figure_of_a_full_run(self):
        d = write_run(os.path.join(self.tmp, "run"))
        r = run_script(PLOT_RUN, d)
        self.assert_ok(r)
        plots = os.path.join(d, "plots")
        self.assert_pngs(plots, ALL_FIGURES, r)
        self.assertEqual(sorted(os.listdir(plots)), sorted(ALL_FIGURES))
        self.assertEqual(r.stderr, "")

    def test_open_loop_run_with_only_a_trace(self):
        """No route, no xte, no EKF, no files beside: path and time series
        only, a note for each figure left out."""
        d = write_run(os.path.join(self.tmp, "open"), ekf=False, feeding=False, extras=False,
                      columns=[c for c in BASE_COLUMNS if c not in ("xte", "roll")])
        os.remove(os.path.join(d, "summary.json"))
        out = os.path.join(self.tmp, "figs")
        r = run_script(PLOT_RUN, d, "--out", out)
        self.assert_ok(r)
        self.assert_pngs(out, ["path.png", "time_series.png"], r)
        self.assertEqual(sorted(os.listdir(out)), ["path.png", "time_series.png"])
        for name in ("ekf.png", "radius.png", "coverage.png", "feeding.png", "scene.png"):
            self.assertIn(f"{name} skipped", r.stderr)
        self.assertIn("no route.csv", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "plots")))

    def test_time_series_panels_follow_the_data(self):
        d = write_run(os.path.join(self.tmp, "run"), extras=False)
        run = plot_run.Run(d)
        self.assertTrue(run.informative("roll"))
        self.assertTrue(run.informative("payload"))
        # A zero column (a model without roll) is not informative, and an
        # absent one neither.
        d2 = write_run(os.path.join(self.tmp, "bare"), ekf=False, feeding=False, extras=False,
                       columns=[c for c in BASE_COLUMNS if c != "payload"])
        run2 = plot_run.Run(d2)
        self.assertFalse(run2.informative("payload"))
        path = os.path.join(d2, "trace.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        h = lines[0].split(",")
        i = h.index("roll")
        out = [lines[0]] + [",".join("0" if j == i else c for j, c in enumerate(line.split(",")))
                            for line in lines[1:]]
        with open(path, "w") as f:
            f.write("\n".join(out) + "\n")
        self.assertFalse(plot_run.Run(d2).informative("roll"))

    def test_columns_json_gives_units(self):
        d = write_run(os.path.join(self.tmp, "run"))
        with open(os.path.join(d, "columns.json"), "w") as f:
            json.dump({"trace.csv": {"xte": {"unit": "mm", "meaning": "cross-track"}}}, f)
        run = plot_run.Run(d)
        self.assertEqual(run.label("xte"), "xte [mm]")
        self.assertEqual(run.label("speed"), "speed [m/s]")
        self.assertEqual(run.meanings["xte"], "cross-track")


class HelperTest(unittest.TestCase):
    def setUp(self):
        import numpy
        self.np = numpy

    def test_counter_increases(self):
        got = plot_run.increases(self.np, [0, 0, 1, 1, 3, float("nan"), 4, 4, 5])
        self.assertEqual(got.tolist(), [2, 4, 6, 8])
        self.assertEqual(plot_run.increases(self.np, [2, 2, 2]).tolist(), [])
        self.assertEqual(plot_run.increases(self.np, []).tolist(), [])

    def test_counter_instants_of_the_fixture(self):
        with tempfile.TemporaryDirectory() as tmp:
            run = plot_run.Run(write_run(os.path.join(tmp, "r"), extras=False))
            np = self.np
            self.assertEqual(plot_run.increases(np, run.col("tag_updates")).tolist(), TAG_AT)
            self.assertEqual(plot_run.increases(np, run.col("rejected")).tolist(), REJECTED_AT)
            self.assertEqual(plot_run.increases(np, run.col("radius_passes")).tolist(),
                             PASSES_AT)
            # The first sample holds the counters' start: an event at k = 0
            # is not an increase.
            self.assertEqual(plot_run.increases(np, run.col("landmark_updates")).tolist(),
                             LANDMARK_AT)
            self.assertEqual(plot_run.worst_point(np, run.col("xte")), WORST_K)

    def test_worst_point_ignores_nan(self):
        self.assertEqual(plot_run.worst_point(self.np, [0.1, float("nan"), -0.4, 0.3]), 2)
        self.assertIsNone(plot_run.worst_point(self.np, [float("nan")] * 3))

    def test_ellipse_axes(self):
        a, b, ang = plot_run.ellipse_axes(4.0, 1.0, 0.0)
        self.assertAlmostEqual(a, 4.0)  # 2 sigma, sigma 2
        self.assertAlmostEqual(b, 2.0)
        self.assertAlmostEqual(ang, 0.0)
        # Rotated by 45 degrees: var_x = var_y, positive covariance.
        a, b, ang = plot_run.ellipse_axes(2.5, 2.5, 1.5)
        self.assertAlmostEqual(a, 4.0)
        self.assertAlmostEqual(b, 2.0)
        self.assertAlmostEqual(ang, math.pi / 4)

    def test_downsample_keeps_the_most_frequent_cell(self):
        np = self.np
        cells = np.array([[2, 2, 1, 1, 3],
                          [2, 1, 1, 3, 3],
                          [0, 0, 2, 2, 3]], dtype=np.uint8)
        got = plot_run.downsample_mode(np, cells, 2)
        # Blocks: [[2,2],[2,1]] -> 2; [[1,1],[1,3]] -> 1; [[3],[3]] + pad 0 -> tie 0/3 -> 0;
        # [[0,0]] + pad -> 0; [[2,2]] + pad -> tie 0/2 -> 0; [[3]] + pad -> 0.
        self.assertEqual(got.tolist(), [[2, 1, 0], [0, 0, 0]])
        self.assertIs(plot_run.downsample_mode(np, cells, 1), cells)

    def test_coverage_counts(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "coverage.json")
            write_coverage(path)
            cells, x0, y0, c, _ = plot_run.read_coverage(self.np, path)
            self.assertEqual(cells.shape, (COVER_NY, COVER_NX))
            self.assertEqual((x0, y0, c), (2.0, -1.0, COVER_CELL))
            counts = self.np.bincount(cells.ravel(), minlength=4).tolist()
            self.assertEqual(counts, [20 * COVER_NY, 100, (140 - 10) * COVER_NY - 100,
                                      10 * COVER_NY])
            # rows[j][i] is the cell at column i of row j.
            self.assertEqual(cells[25, 45], 1)
            self.assertEqual(cells[0, 105], 3)


class MalformedRunTest(Case):
    def test_not_a_number_names_file_line_and_column(self):
        d = write_run(os.path.join(self.tmp, "run"), extras=False)
        path = os.path.join(d, "trace.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        h = lines[0].split(",")
        cells = lines[5].split(",")
        cells[h.index("speed")] = "fast"
        lines[5] = ",".join(cells)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, f"{path}:6", "column 'speed'", "'fast' is not a number")

    def test_ragged_row(self):
        d = write_run(os.path.join(self.tmp, "run"), extras=False)
        path = os.path.join(d, "trace.csv")
        with open(path, "a") as f:
            f.write("1,2,3\n")
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, f"{path}:{N + 2}", "3 fields")

    def test_missing_required_column(self):
        d = write_run(os.path.join(self.tmp, "run"), extras=False,
                      columns=[c for c in BASE_COLUMNS if c != "y"])
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, "trace.csv", "missing column(s) y")

    def test_header_only(self):
        d = os.path.join(self.tmp, "run")
        os.makedirs(d)
        with open(os.path.join(d, "trace.csv"), "w") as f:
            f.write("t,x,y\n")
        self.assert_user_error(run_script(PLOT_RUN, d), "trace.csv", "no rows")

    def test_malformed_coverage(self):
        d = write_run(os.path.join(self.tmp, "run"))
        rows = ["2" * COVER_NX for _ in range(COVER_NY)]
        rows[3] = rows[3][:-1]
        write_coverage(os.path.join(d, "coverage.json"), rows)
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, "coverage.json", "rows[3]", f"expected nx = {COVER_NX}")
        rows[3] = "2" * (COVER_NX - 1) + "7"
        write_coverage(os.path.join(d, "coverage.json"), rows)
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, "coverage.json", f"rows[3][{COVER_NX - 1}] is '7'")

    def test_feeding_csv_without_a_column(self):
        d = write_run(os.path.join(self.tmp, "run"))
        with open(os.path.join(d, "feeding.csv"), "w") as f:
            f.write("portion,row,target_s_m\n0,0,1.0\n")
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, "feeding.csv", "missing column(s)", "error_m")

    def test_malformed_summary(self):
        d = write_run(os.path.join(self.tmp, "run"), extras=False)
        with open(os.path.join(d, "summary.json"), "w") as f:
            f.write('{"status": ')
        r = run_script(PLOT_RUN, d)
        self.assert_user_error(r, "summary.json:1:", "malformed JSON")

    def test_neither_run_nor_study(self):
        d = os.path.join(self.tmp, "empty")
        os.makedirs(d)
        with open(os.path.join(d, "notes.txt"), "w") as f:
            f.write("x")
        for script in (PLOT_RUN, REPORT):
            r = run_script(script, d)
            self.assert_user_error(r, d, "trace.csv", "summary.json", "runs.csv", "notes.txt")

    def test_missing_directory(self):
        d = os.path.join(self.tmp, "nowhere")
        for script in (PLOT_RUN, REPORT):
            self.assert_user_error(run_script(script, d), d, "no such directory")


class ReportTest(Case):
    def check_images(self, p):
        for img in p.imgs:
            src = img["src"]
            prefix = "data:image/png;base64,"
            self.assertTrue(src.startswith(prefix), src[:40])
            w, h = png_size(base64.b64decode(src[len(prefix):]))
            self.assertGreater(w, 300)
            self.assertGreater(h, 300)
            self.assertTrue(img.get("alt"))

    def test_run_report(self):
        d = write_run(os.path.join(self.tmp, "run"))
        r = run_script(REPORT, d)
        self.assert_ok(r)
        out = os.path.join(d, "report.html")
        self.assertEqual(r.stdout.strip(), out)
        p = parse_report(out)
        self.assertEqual(len(p.imgs), len(ALL_FIGURES))
        self.check_images(p)
        self.assertEqual(p.external, [])
        self.assertEqual(p.scripts, 0)
        heads = [h[1] for h in p.headings]
        self.assertIn("Run synthetic_feeding", heads)
        for h in ("Figures", "Summary", "Columns"):
            self.assertIn(h, heads)
        for f in ALL_FIGURES:
            self.assertIn("fig-" + f[:-4], p.ids)
        text = " ".join(p.text)
        # Nested objects are sub-tables; lists of objects are tables.
        self.assertGreaterEqual(p.max_depth, 3)
        self.assertIn("deep_value_marker", text)
        self.assertIn("xte_per_segment", text)
        self.assertEqual(p.rows_in.get("summary-xte_per_segment"), 4)  # header + 3
        self.assertIn("simulated time", text)  # columns.json
        # No figure left in the run directory: the report is one file.
        self.assertFalse(os.path.exists(os.path.join(d, "plots")))

    def test_run_report_out_and_skipped_figures(self):
        d = write_run(os.path.join(self.tmp, "open"), ekf=False, feeding=False, extras=False)
        out = os.path.join(self.tmp, "elsewhere", "r.html")
        r = run_script(REPORT, d, "--out", out)
        self.assert_ok(r)
        p = parse_report(out)
        self.assertEqual(len(p.imgs), 2)
        self.check_images(p)
        text = " ".join(p.text)
        self.assertIn("no coverage.json", text)  # the figures not drawn, and why

    def test_study_report(self):
        d = study_fixtures.make_grid_study(os.path.join(self.tmp, "grid"))
        r = run_script(REPORT, d)
        self.assert_ok(r)
        p = parse_report(os.path.join(d, "report.html"))
        # paths, viable map, boxplots of cost and xte_max_m
        self.assertEqual(len(p.imgs), 4)
        self.check_images(p)
        self.assertEqual(p.external, [])
        heads = [h[1] for h in p.headings]
        self.assertIn("Study tag_grid", heads)
        for h in ("Candidates", "Figures", "Summary"):
            self.assertIn(h, heads)
        with open(os.path.join(d, "candidates.csv")) as f:
            n = sum(1 for _ in csv.reader(f)) - 1
        self.assertEqual(p.rows_in.get("candidates"), n + 1)
        self.assertIn('stanley, "tuned"', " ".join(p.text))
        self.assertFalse(os.path.exists(os.path.join(d, "plots")))

    def test_unwritable_out(self):
        d = write_run(os.path.join(self.tmp, "run"), extras=False)
        blocker = os.path.join(self.tmp, "file")
        with open(blocker, "w") as f:
            f.write("x")
        r = run_script(REPORT, d, "--out", os.path.join(blocker, "r.html"))
        self.assert_user_error(r, os.path.join(blocker, "r.html"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
