#!/usr/bin/env python3
"""Tests scripts/plot_study.py on synthetic study directories.

Run by ctest (scripts.plot_study) with the plotting venv's Python
(scripts/setup_plot_env.sh). The fixture generator below writes study
directories in the format `furrow study` writes: a 2-parameter grid with a
known viable border (plus a text-labelled alternative, failed runs and
RFC-4180 quoted labels), a per-instance golden-section study with
searches.csv, a single all-non-viable candidate and a large grid. The
script runs as a subprocess on them; its border logic is unit-tested by
importing it.
"""
import csv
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
SCRIPT = os.path.normpath(os.path.join(HERE, "..", "..", "scripts", "plot_study.py"))


def load_module():
    spec = importlib.util.spec_from_file_location("plot_study", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


plot_study = load_module()


# --------------------------------------------------------------------------
# Fixture generator

# Recorded metrics, as in summary.json "metrics"; runs.csv follows them with
# cost and viable. tag_spacing_m is a metric of every study and a design
# parameter of some, so runs.csv may hold that column name twice.
METRICS = ["xte_max_m", "xte_rms_m", "time_s", "tag_spacing_m"]
RUN_METRICS = METRICS + ["cost", "viable"]


def fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def write_csv(path, header, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")  # quotes per RFC 4180
        w.writerow(header)
        for row in rows:
            w.writerow([fmt(v) for v in row])


def write_study(d, name, method, design, test_params, candidates, runs,
                searches=None, search_parameter=None, map_parameters=None,
                route=True, path_points=30):
    """Writes a study directory in the layout of src/io/study_journal.cc and
    src/io/study_outputs.cc.

    design: [(name, kind, numeric)]; candidates: [{param: value}] (a
    per-instance searched parameter: None); runs: [dict(run_id, candidate,
    instance, evaluation, design={...}, test={...}, status, metrics={...})];
    searches: [dict(candidate, instance (None: per candidate), value,
    best_cost, evaluations, converged)].
    """
    os.makedirs(d, exist_ok=True)
    names = [p[0] for p in design]
    # runs.csv
    header = (["run_id", "candidate", "instance", "evaluation"] + names + test_params
              + ["seed", "status", "message"] + RUN_METRICS + ["wall_time_s"])
    rows = []
    for r in runs:
        ok = r["status"] == "ok"
        m = r["metrics"] if ok else {}
        rows.append([r["run_id"], r["candidate"], r["instance"], r["evaluation"]]
                    + [r["design"][n] for n in names]
                    + [r["test"][t] for t in test_params]
                    + [1000 + r["instance"], r["status"],
                       "" if ok else "CVODE: too much work, at t = 3.5 s"]
                    + [m.get(k) for k in METRICS]
                    + [m.get("cost"), bool(ok and m["viable"]), 0.25])
    write_csv(os.path.join(d, "runs.csv"), header, rows)

    # candidates.csv
    header = ["candidate"] + names + ["runs", "failed", "viable", "rank", "cost",
                                      "cost_min", "cost_mean", "cost_max"]
    for k in METRICS:
        header += [f"{k}_min", f"{k}_mean", f"{k}_max"]
    rows = []
    viable_costs = []
    summaries = []
    for c, values in enumerate(candidates):
        mine = [r for r in runs if r["candidate"] == c]
        if searches is not None:
            mine = [r for r in mine if r["evaluation"] == 0]  # (simplified)
        failed = sum(r["status"] != "ok" for r in mine)
        viable = bool(mine) and all(r["status"] == "ok" and r["metrics"]["viable"]
                                    for r in mine)
        stats = {}
        for k in ["cost"] + METRICS:
            xs = [r["metrics"].get(k) for r in mine if r["status"] == "ok"]
            xs = [x for x in xs if x is not None]
            stats[k] = (min(xs), sum(xs) / len(xs), max(xs)) if xs else (None,) * 3
        summaries.append((values, len(mine), failed, viable, stats))
        if viable:
            viable_costs.append((stats["cost"][1], c))
    rank = {c: i + 1 for i, (_, c) in enumerate(sorted(viable_costs))}
    for c, (values, n, failed, viable, stats) in enumerate(summaries):
        row = [c] + [values.get(n_) for n_ in names] + [n, failed, viable, rank.get(c)]
        row += [stats["cost"][1]] + list(stats["cost"])
        for k in METRICS:
            row += list(stats[k])
        rows.append(row)
    write_csv(os.path.join(d, "candidates.csv"), header, rows)

    # searches.csv
    if searches is not None:
        header = (["candidate", "instance"] + names
                  + ["best_cost", "evaluations", "converged", "message"])
        rows = []
        for s in searches:
            values = dict(candidates[s["candidate"]])
            values[search_parameter] = s["value"]
            rows.append([s["candidate"], s["instance"]] + [values[n] for n in names]
                        + [s["best_cost"], s["evaluations"], s["converged"],
                           "" if s["converged"] else "max_evaluations reached"])
        write_csv(os.path.join(d, "searches.csv"), header, rows)

    # paths.csv and route.csv: a 20 m row, each run offset by its cost.
    rows = []
    for r in runs:
        off = (r["metrics"]["cost"] if r["status"] == "ok" else 0.5) * 0.2
        n = path_points if r["status"] == "ok" else path_points // 3
        for i in range(n):
            x = 20.0 * i / (path_points - 1)
            rows.append([r["run_id"], x, 2.0 * math.sin(x / 6.0) + off * math.sin(x)])
    write_csv(os.path.join(d, "paths.csv"), ["run_id", "x_m", "y_m"], rows)
    if route:
        write_csv(os.path.join(d, "route.csv"), ["x_m", "y_m"],
                  [[x, 2.0 * math.sin(x / 6.0)] for x in (0.5 * i for i in range(41))])

    summary = {
        "study": name,
        "scenario": "config/scenarios/mink_dual_tag.yaml",
        "method": method,
        "design_parameters": [{"name": n, "kind": k, "numeric": num}
                              for n, k, num in design],
        "test_parameters": test_params,
        "metrics": METRICS,
        "criterion": {"cost": "xte_rms_m + 0.01 * time_s",
                      "constraints": ["xte_max_m <= 0.1"]},
        "runs": len(runs),
        "failed": sum(r["status"] != "ok" for r in runs),
        "candidates": len(candidates),
        "viable": len(rank),
        "best_candidate": min(rank, key=rank.get) if rank else None,
        "search_parameter": search_parameter,
        "plot_metrics": [],
    }
    if map_parameters is None:  # as furrow study: the first two numeric ones
        numeric = [n for n, _, num in design if num]
        map_parameters = numeric[:2] if len(numeric) >= 2 else None
    if map_parameters is not None:
        summary["map_parameters"] = map_parameters
    with open(os.path.join(d, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=2)
    return d


SPACINGS = [0.5, 1.0, 1.5, 2.0]
SPEEDS = [0.4, 0.8, 1.2]
TRACKERS = ["pure_pursuit", 'stanley, "tuned"']  # a comma and quotes: RFC 4180
SHIFTS = [0.0, 0.05, 0.1]
# Largest viable speed per tag spacing (pure pursuit); stanley fails at
# (1.0 m, 0.8 m/s) only, so that merged point is not viable.
SPEED_LIMIT = {0.5: 1.2, 1.0: 0.8, 1.5: 0.4, 2.0: None}


def grid_viable(spacing, speed, tracker):
    limit = SPEED_LIMIT[spacing]
    if tracker != TRACKERS[0] and (spacing, speed) == (1.0, 0.8):
        return False
    return limit is not None and speed <= limit + 1e-9


def make_grid_study(d):
    design = [("tag_spacing_m", "range", True), ("speed_mps", "values", True),
              ("tracker", "alternatives", False)]
    candidates, runs = [], []
    for sp in SPACINGS:
        for v in SPEEDS:
            for tr in TRACKERS:
                candidates.append({"tag_spacing_m": sp, "speed_mps": v, "tracker": tr})
    for c, values in enumerate(candidates):
        ok = grid_viable(values["tag_spacing_m"], values["speed_mps"], values["tracker"])
        for i, shift in enumerate(SHIFTS):
            xte = (0.05 if ok else 0.2) + 0.01 * i + 0.02 * values["tag_spacing_m"]
            status = "ok"
            if c == 5 and i == 1:
                status = "failed"
            if c == 22 and i == 2:
                status = "load_error"
            runs.append({"run_id": c * len(SHIFTS) + i, "candidate": c, "instance": i,
                         "evaluation": 0, "design": values, "test": {"cg_shift_m": shift},
                         "status": status,
                         "metrics": {"xte_max_m": xte, "xte_rms_m": xte / 3,
                                     "time_s": 20 / values["speed_mps"],
                                     "cost": xte / 3 + 0.2 / values["speed_mps"],
                                     "viable": ok}})
    # Candidates with a failed run are not viable, whatever the grid says.
    return write_study(d, "tag_grid", "grid", design, ["cg_shift_m"], candidates, runs)


def make_search_study(d, per_instance=True):
    design = [("speed_mps", "range", True), ("tracker", "alternatives", False),
              ("tag_spacing_m", "range", True)]
    candidates, runs, searches = [], [], []
    for v in [0.4, 0.8]:
        for tr in TRACKERS:
            candidates.append({"speed_mps": v, "tracker": tr, "tag_spacing_m": None})
    evaluations = [1.0, 2.0, 1.5, 1.25, 1.4]
    E, I = len(evaluations), len(SHIFTS)
    for c, values in enumerate(candidates):
        for i, shift in enumerate(SHIFTS):
            limit = 1.6 - values["speed_mps"] * 0.5 - 0.5 * shift
            best = None
            for e, spacing in enumerate(evaluations):
                ok = spacing <= limit
                if ok and (best is None or spacing > best):
                    best = spacing
                run_values = dict(values, tag_spacing_m=spacing)
                xte = 0.08 * spacing / limit
                runs.append({"run_id": ((c * E) + e) * I + i, "candidate": c,
                             "instance": i, "evaluation": e, "design": run_values,
                             "test": {"cg_shift_m": shift},
                             "status": "failed" if (c, i, e) == (3, 2, 1) else "ok",
                             "metrics": {"xte_max_m": xte, "xte_rms_m": xte / 3,
                                         "time_s": 30.0, "cost": -spacing if ok else 10.0,
                                         "viable": ok}})
            searches.append({"candidate": c, "instance": i, "value": best,
                             "best_cost": -best if best else None, "evaluations": E,
                             "converged": not (c == 1 and i == 0)})
    if not per_instance:
        # One search per candidate over the whole test set: the largest
        # spacing viable in every instance; the candidate holds it.
        per_candidate = []
        for c in range(len(candidates)):
            best = min(s["value"] for s in searches if s["candidate"] == c)
            candidates[c]["tag_spacing_m"] = best
            per_candidate.append({"candidate": c, "instance": None, "value": best,
                                  "best_cost": -best, "evaluations": E, "converged": True})
        searches = per_candidate
    return write_study(d, "tag_search", "golden_section", design, ["cg_shift_m"],
                       candidates, runs, searches=searches,
                       search_parameter="tag_spacing_m")


def make_single_study(d):
    """One candidate, two numeric parameters, nothing viable, a failed run."""
    design = [("speed_mps", "range", True), ("lookahead_m", "values", True)]
    values = {"speed_mps": 2.0, "lookahead_m": 0.3}
    runs = []
    for i in range(3):
        runs.append({"run_id": i, "candidate": 0, "instance": i, "evaluation": 0,
                     "design": values, "test": {"cg_shift_m": SHIFTS[i]},
                     "status": "failed" if i == 0 else "ok",
                     "metrics": {"xte_max_m": 0.5, "xte_rms_m": 0.2, "time_s": 10.0,
                                 "cost": 0.3 + i, "viable": False}})
    return write_study(d, "single", "grid", design, ["cg_shift_m"], [values], runs,
                       route=False)


def make_large_study(d, n=10, instances=15):
    """n x n candidates times `instances` runs: thousands of paths."""
    design = [("speed_mps", "range", True), ("cg_shift_m", "range", True)]
    candidates = [{"speed_mps": 0.2 * (a + 1), "cg_shift_m": 0.01 * b}
                  for a in range(n) for b in range(n)]
    runs = []
    for c, values in enumerate(candidates):
        ok = values["speed_mps"] <= 1.2 - 5 * values["cg_shift_m"]
        for i in range(instances):
            cost = values["speed_mps"] * 0.1 + 0.01 * i
            runs.append({"run_id": c * instances + i, "candidate": c, "instance": i,
                         "evaluation": 0, "design": values, "test": {"seed_offset": i},
                         "status": "ok",
                         "metrics": {"xte_max_m": cost, "xte_rms_m": cost / 2,
                                     "time_s": 5.0, "cost": cost, "viable": ok}})
    return write_study(d, "large", "refine", design, ["seed_offset"], candidates, runs,
                       map_parameters=["cg_shift_m", "speed_mps"], path_points=12)


# --------------------------------------------------------------------------
# Helpers


def png_size(path):
    """(width, height) from a PNG's IHDR chunk; fails on a non-PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        raise AssertionError(f"{path}: not a PNG (signature {head[:8]!r})")
    if head[12:16] != b"IHDR":
        raise AssertionError(f"{path}: no IHDR chunk first")
    return struct.unpack(">II", head[16:24])


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True,
                          text=True, timeout=300)


class ScriptCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="plot_study_test_")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def assert_ok(self, result):
        self.assertEqual(result.returncode, 0,
                         f"exit {result.returncode}\nstdout:\n{result.stdout}\n"
                         f"stderr:\n{result.stderr}")
        self.assertNotIn("Traceback", result.stderr)

    def assert_pngs(self, plot_dir, names, result):
        printed = set(result.stdout.split())
        for name in names:
            path = os.path.join(plot_dir, name)
            self.assertTrue(os.path.isfile(path), f"{path} not written; "
                            f"stdout: {result.stdout} stderr: {result.stderr}")
            w, h = png_size(path)
            self.assertGreater(w, 200, path)
            self.assertGreater(h, 200, path)
            self.assertGreater(os.path.getsize(path), 5000, path)
            self.assertIn(path, printed, f"{path} not printed")

    def assert_user_error(self, result, *words):
        self.assertEqual(result.returncode, 2,
                         f"stdout:\n{result.stdout}\nstderr:\n{result.stderr}")
        self.assertNotIn("Traceback", result.stderr)
        for w in words:
            self.assertIn(w, result.stderr)


class GridStudyTest(ScriptCase):
    def test_grid_figures(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        r = run_script(d)
        self.assert_ok(r)
        plots = os.path.join(d, "plots")
        expected = ["paths.png", "viable_map.png", "boxplot_cost.png",
                    "boxplot_xte_max_m.png"]
        self.assert_pngs(plots, expected, r)
        self.assertEqual(sorted(os.listdir(plots)), sorted(expected))

    def test_border_of_the_grid_fixture(self):
        """The border read back from the fixture's candidates.csv."""
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        study = plot_study.Study(d)
        x, y = study.map_axes()
        self.assertEqual((x, y), ("tag_spacing_m", "speed_mps"))
        border = plot_study.viable_border(study.cand_design[x], study.cand_design[y],
                                          study.cand_viable)
        # Candidate 5 (0.5 m, 1.2 m/s, stanley) has a failed run: not viable,
        # so the merged point (0.5, 1.2) is not either.
        self.assertEqual(border, [(0.5, 0.8), (1.0, 0.4), (1.5, 0.4), (2.0, None)])
        # Text labels with a comma and quotes survive the CSV round trip.
        self.assertIn(TRACKERS[1], study.cand_design["tracker"])

    def test_column_named_twice(self):
        """runs.csv has tag_spacing_m as a design value and as a metric."""
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        study = plot_study.Study(d)
        self.assertEqual(study.runs.header.count("tag_spacing_m"), 2)
        self.assertEqual(sorted(set(study.runs.floats("tag_spacing_m"))), SPACINGS)
        self.assertTrue(all(math.isnan(v) for v in study.metric_values("tag_spacing_m")))
        self.assertEqual(study.metric_values("xte_max_m")[0], study.runs.floats("xte_max_m")[0])

    def test_metric_option_and_out_dir(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        out = os.path.join(self.tmp, "elsewhere", "figs")
        r = run_script(d, "--out", out, "--metric", "time_s", "--metric", "wall_time_s")
        self.assert_ok(r)
        self.assert_pngs(out, ["paths.png", "viable_map.png", "boxplot_time_s.png",
                               "boxplot_wall_time_s.png"], r)
        self.assertFalse(os.path.exists(os.path.join(out, "boxplot_cost.png")))
        self.assertFalse(os.path.exists(os.path.join(d, "plots")))

    def test_unknown_metric(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        r = run_script(d, "--metric", "no_such_metric")
        self.assert_user_error(r, "no_such_metric", "runs.csv", "xte_max_m")


def write_scene(d, candidate, clearance=0.08):
    """A scene as `furrow study` writes it: a body box and an arm's two
    links over a cage, a wall and a pole."""
    def shape(name, kind, size, pos, yaw=0.0):
        c, s = math.cos(yaw), math.sin(yaw)
        return {"name": name, "kind": kind, "size": size, "position": pos,
                "rotation": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}
    scene = {"t_s": 36.1, "clearance_m": clearance,
             "robot": [shape("base_link", "box", [1.6, 0.7, 0.5], [-0.9, 0.8, 0.42]),
                       shape("arm_right_beam", "box", [0.1, 0.3, 0.08], [-0.5, 0.1, 1.25]),
                       shape("arm_right_spout", "cylinder", [0.03, 0.03, 0.25], [-0.5, -0.05, 1.12])],
             "objects": [shape("cage 1", "box", [1.0, 0.8, 0.9], [0.5, -0.4, 0.45]),
                         shape("wall 0", "box", [27.0, 0.05, 0.9], [8.5, 0.0, 0.45]),
                         shape("pole 1", "cylinder", [0.05, 0.05, 2.0], [-3.0, 0.1, 1.0]),
                         shape("cage 9", "box", [1.0, 0.8, 0.9], [40.5, -0.4, 0.45])]}
    os.makedirs(os.path.join(d, "scenes"), exist_ok=True)
    with open(os.path.join(d, "scenes", f"candidate_{candidate}.json"), "w") as f:
        json.dump(scene, f)


class SceneTest(ScriptCase):
    def test_arm_views_of_each_scene(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        write_scene(d, 0)
        write_scene(d, 3, clearance=0.012)
        r = run_script(d)
        self.assert_ok(r)
        self.assert_pngs(os.path.join(d, "plots"), ["arm_views_0.png", "arm_views_3.png"], r)

    def test_malformed_scene(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        os.makedirs(os.path.join(d, "scenes"))
        with open(os.path.join(d, "scenes", "candidate_0.json"), "w") as f:
            f.write('{"robot": 3}')
        self.assert_user_error(run_script(d), "candidate_0.json", "'robot'")


class SearchStudyTest(ScriptCase):
    def test_golden_section_figures(self):
        d = make_search_study(os.path.join(self.tmp, "search"))
        r = run_script(d)
        self.assert_ok(r)
        plots = os.path.join(d, "plots")
        self.assert_pngs(plots, ["paths.png", "boxplot_cost.png", "boxplot_xte_max_m.png",
                                 "boxplot_best_tag_spacing_m.png"], r)
        # The map's tag_spacing_m is searched per instance: no value per
        # candidate, no map.
        self.assertFalse(os.path.exists(os.path.join(plots, "viable_map.png")))
        self.assertIn("viable_map.png skipped", r.stderr)

    def test_best_runs_are_those_at_the_best_value(self):
        d = make_search_study(os.path.join(self.tmp, "search"))
        study = plot_study.Study(d)
        plotter = plot_study.Plotter(study, self.tmp)
        chosen = plotter._best_runs()
        spacing = study.runs.floats("tag_spacing_m")
        best = {(c, i): v for c, i, v in zip(study.searches.ints("candidate"),
                                            study.searches.ints("instance"),
                                            study.searches.floats("tag_spacing_m"))}
        self.assertEqual(sorted(chosen), [0, 1, 2, 3])
        for c, ks in chosen.items():
            self.assertEqual(len(ks), len(SHIFTS))
            for k in ks:
                self.assertEqual(spacing[k], best[(c, study.run_instance[k])])

    def test_per_candidate_search(self):
        d = make_search_study(os.path.join(self.tmp, "search"), per_instance=False)
        r = run_script(d)
        self.assert_ok(r)
        # The candidates hold the best spacing: summary.json's map over
        # speed_mps and tag_spacing_m has points.
        self.assert_pngs(os.path.join(d, "plots"),
                         ["paths.png", "viable_map.png", "boxplot_cost.png",
                          "boxplot_best_tag_spacing_m.png"], r)

    def test_missing_searches_csv(self):
        d = make_search_study(os.path.join(self.tmp, "search"))
        os.remove(os.path.join(d, "searches.csv"))
        r = run_script(d)
        self.assert_user_error(r, os.path.join(d, "searches.csv"), "missing")


class EdgeCaseTest(ScriptCase):
    def test_single_candidate_nothing_viable(self):
        d = make_single_study(os.path.join(self.tmp, "single"))
        r = run_script(d)
        self.assert_ok(r)
        self.assert_pngs(os.path.join(d, "plots"), ["paths.png", "viable_map.png",
                                                    "boxplot_cost.png",
                                                    "boxplot_xte_max_m.png"], r)

    def test_all_runs_failed(self):
        d = make_single_study(os.path.join(self.tmp, "failed"))
        path = os.path.join(d, "runs.csv")
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        h = rows[0]
        for row in rows[1:]:
            row[h.index("status")] = "failed"
            for m in METRICS:
                row[h.index(m)] = ""
        write_csv(path, h, rows[1:])
        os.remove(os.path.join(d, "paths.csv"))  # a study that stored no paths
        r = run_script(d)
        self.assert_ok(r)
        self.assert_pngs(os.path.join(d, "plots"), ["viable_map.png", "boxplot_cost.png"], r)
        self.assertIn("paths.png skipped", r.stderr)

    def test_thousands_of_runs(self):
        d = make_large_study(os.path.join(self.tmp, "large"))
        r = run_script(d)
        self.assert_ok(r)
        self.assert_pngs(os.path.join(d, "plots"), ["paths.png", "viable_map.png",
                                                    "boxplot_cost.png"], r)


class UserErrorTest(ScriptCase):
    def test_missing_dir(self):
        missing = os.path.join(self.tmp, "no_such_study")
        r = run_script(missing)
        self.assert_user_error(r, missing)

    def test_without_matplotlib(self):
        """Outside the venv (no site-packages): a clear message, exit 2."""
        d = make_single_study(os.path.join(self.tmp, "single"))
        r = subprocess.run([sys.executable, "-S", SCRIPT, d], capture_output=True,
                           text=True, timeout=60)
        self.assert_user_error(r, "is not installed", "scripts/setup_plot_env.sh")

    def test_usage_error(self):
        r = run_script()
        self.assert_user_error(r, "DIR")

    def test_not_a_study_dir(self):
        r = run_script(self.tmp)
        self.assert_user_error(r, os.path.join(self.tmp, "summary.json"), "missing")

    def test_malformed_summary(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        with open(os.path.join(d, "summary.json"), "w") as f:
            f.write('{"study": "x", "design_parameters": [')
        r = run_script(d)
        self.assert_user_error(r, os.path.join(d, "summary.json"), "malformed JSON")

    def test_summary_without_design_parameters(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump({"study": "x"}, f)
        r = run_script(d)
        self.assert_user_error(r, "summary.json", "design_parameters")

    def test_missing_runs_column(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        path = os.path.join(d, "runs.csv")
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        i = rows[0].index("cost")
        write_csv(path, [c for j, c in enumerate(rows[0]) if j != i],
                  [[c for j, c in enumerate(row) if j != i] for row in rows[1:]])
        r = run_script(d)
        self.assert_user_error(r, path, "cost")

    def test_missing_candidates_csv(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        os.remove(os.path.join(d, "candidates.csv"))
        r = run_script(d)
        self.assert_user_error(r, os.path.join(d, "candidates.csv"), "missing")

    def test_not_a_number(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        path = os.path.join(d, "candidates.csv")
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        rows[3][rows[0].index("speed_mps")] = "fast"
        write_csv(path, rows[0], rows[1:])
        r = run_script(d)
        self.assert_user_error(r, f"{path}:4", "speed_mps", "fast")

    def test_ragged_row(self):
        d = make_grid_study(os.path.join(self.tmp, "grid"))
        with open(os.path.join(d, "paths.csv"), "a") as f:
            f.write("1,2\n")
        r = run_script(d)
        self.assert_user_error(r, "paths.csv", "fields")


class BorderTest(unittest.TestCase):
    """viable_border and its step line on a known grid."""

    # x = CG shift, y = speed; viable below a falling limit, plus a hole.
    GRID_X = [0.0, 0.1, 0.2, 0.3]
    GRID_Y = [0.2, 0.4, 0.6, 0.8]
    LIMIT = {0.0: 0.8, 0.1: 0.6, 0.2: 0.2, 0.3: None}

    def grid(self, hole=None):
        xs, ys, ok = [], [], []
        for x in self.GRID_X:
            for y in self.GRID_Y:
                lim = self.LIMIT[x]
                xs.append(x)
                ys.append(y)
                ok.append(lim is not None and y <= lim and (x, y) != hole)
        return xs, ys, ok

    def test_known_grid(self):
        xs, ys, ok = self.grid()
        self.assertEqual(plot_study.viable_border(xs, ys, ok),
                         [(0.0, 0.8), (0.1, 0.6), (0.2, 0.2), (0.3, None)])

    def test_input_order_does_not_matter(self):
        xs, ys, ok = self.grid()
        order = list(reversed(range(len(xs))))
        self.assertEqual(
            plot_study.viable_border([xs[i] for i in order], [ys[i] for i in order],
                                     [ok[i] for i in order]),
            plot_study.viable_border(xs, ys, ok))

    def test_largest_viable_y_skips_a_hole(self):
        xs, ys, ok = self.grid(hole=(0.0, 0.4))
        border = plot_study.viable_border(xs, ys, ok)
        self.assertEqual(border[0], (0.0, 0.8))
        contiguous = plot_study.viable_border(xs, ys, ok, contiguous=True)
        self.assertEqual(contiguous, [(0.0, 0.2), (0.1, 0.6), (0.2, 0.2), (0.3, None)])

    def test_shared_point_viable_only_if_all_are(self):
        # Two candidates per (x, y), differing in a third parameter; one of
        # them fails at (0.1, 0.6).
        xs, ys, ok = self.grid()
        xs2, ys2, ok2 = list(xs), list(ys), list(ok)
        for i, (x, y) in enumerate(zip(xs, ys)):
            if (x, y) == (0.1, 0.6):
                ok2[i] = False
        border = plot_study.viable_border(xs + xs2, ys + ys2, ok + ok2)
        self.assertEqual(border[1], (0.1, 0.4))
        points = plot_study.aggregate_points(xs + xs2, ys + ys2, ok + ok2)
        self.assertEqual(points[(0.1, 0.6)], (False, 2))
        self.assertEqual(points[(0.0, 0.8)], (True, 2))

    def test_float_noise_merges(self):
        border = plot_study.viable_border([0.1 + 0.2, 0.3], [1.0, 1.0], [True, False])
        self.assertEqual(border, [(0.3, None)])

    def test_nothing_viable_no_border(self):
        xs, ys, ok = self.grid()
        none = [False] * len(ok)
        border = plot_study.viable_border(xs, ys, none)
        self.assertTrue(all(y is None for _, y in border))
        self.assertEqual(plot_study.border_polyline(border), ([], []))

    def test_nan_coordinates_ignored(self):
        border = plot_study.viable_border([0.0, math.nan, 1.0], [1.0, 2.0, math.nan],
                                          [True, True, True])
        self.assertEqual(border, [(0.0, 1.0)])

    def test_step_line(self):
        px, py = plot_study.border_polyline([(0.0, 0.8), (0.1, 0.6), (0.2, None),
                                             (0.3, 0.2)])
        self.assertEqual(len(px), len(py))
        for got, want in zip(px[:4], [-0.05, 0.05, 0.05, 0.15]):
            self.assertAlmostEqual(got, want)
        self.assertEqual(py[:4], [0.8, 0.8, 0.6, 0.6])
        self.assertTrue(math.isnan(px[4]) and math.isnan(py[4]))
        self.assertAlmostEqual(px[5], 0.25)
        self.assertAlmostEqual(px[6], 0.35)
        self.assertEqual(py[5:], [0.2, 0.2])
        # A single x value still draws a visible segment.
        px, py = plot_study.border_polyline([(2.0, 1.0)])
        self.assertEqual(py, [1.0, 1.0])
        self.assertLess(px[0], 2.0)
        self.assertGreater(px[1], 2.0)


class LabelTest(unittest.TestCase):
    def test_units_from_suffixes(self):
        self.assertEqual(plot_study.axis_label("xte_max_m"), "xte max [m]")
        self.assertEqual(plot_study.axis_label("speed_mps"), "speed [m/s]")
        self.assertEqual(plot_study.axis_label("time_s"), "time [s]")
        self.assertEqual(plot_study.axis_label("mass_kg"), "mass [kg]")
        self.assertEqual(plot_study.axis_label("heading_deg"), "heading [deg]")
        self.assertEqual(plot_study.axis_label("cost"), "cost")
        self.assertEqual(plot_study.axis_label("tracker"), "tracker")


if __name__ == "__main__":
    unittest.main(verbosity=2)
