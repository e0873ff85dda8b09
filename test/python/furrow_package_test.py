"""Tests of the Python package furrow (python/), installed into the
project's venv by scripts/setup_python.sh, against Furrow's own command
line and against analytic results:

- load_scenario with overrides runs the same run as `furrow run --set`:
  the trace's every column equal to trace.csv's, bit for bit, and the
  summary equal to summary.json but for the wall-clock fields;
- a bad file or override raises InputError with the file, line, column
  and field furrow validate names;
- the plant's right-hand side is the kinematic bicycle's equations;
- a path tracker steers back towards the route and is 0 on it;
- run_study writes the files `furrow study` writes, byte for byte;
- read_lcm_log decodes a log `furrow run --lcm-log` wrote: the command
  channel carries the trace's speed commands, pandas frames match, and a
  damaged log names its byte offset.

Usage: furrow_package_test.py FURROW_EXECUTABLE SOURCE_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import furrow

FURROW = None
SOURCE = None

# summary.json fields that depend on the wall clock.
WALL_FIELDS = {"wall_time_s", "realtime_factor"}


def scenario(name):
    return os.path.join(SOURCE, "config", "scenarios", name + ".yaml")


def read_trace_csv(path):
    """trace.csv as {column: list of str}."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    names = lines[0].split(",")
    cols = {n: [] for n in names}
    for line in lines[1:]:
        for n, c in zip(names, line.split(",")):
            cols[n].append(c)
    return cols


class Temp(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="furrow_py_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def cli(self, *args, check=True):
        p = subprocess.run([FURROW, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            self.fail(f"furrow {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
        return p


class RunTest(Temp):
    def test_run_with_overrides_is_the_cli_run_with_set(self):
        overrides = {"controller.cruise_speed_mps": 1.2, "simulation.duration_s": 30}
        sc = furrow.load_scenario(scenario("asubot_route"), overrides=overrides)
        self.assertEqual(sc.name, "asubot_route")
        self.assertEqual(sc.overrides, [("controller.cruise_speed_mps", "1.2"),
                                        ("simulation.duration_s", "30")])
        self.assertEqual(sc.duration_s, 30.0)
        result = furrow.run(sc)
        self.assertTrue(result.ok)
        out = os.path.join(self.dir, "cli")
        self.cli("run", scenario("asubot_route"), "--out", out, "--quiet",
                 "--set", "controller.cruise_speed_mps=1.2", "--set", "simulation.duration_s=30")
        csv = read_trace_csv(os.path.join(out, "trace.csv"))
        self.assertEqual(list(result.trace), list(csv))
        for name, cells in csv.items():
            values = result.trace[name]
            self.assertIsInstance(values, np.ndarray, name)
            self.assertEqual(values.dtype, np.float64, name)
            self.assertEqual(len(values), len(cells), name)
            expected = np.array([float(c) for c in cells])
            same = (values == expected) | (np.isnan(values) & np.isnan(expected))
            self.assertTrue(same.all(), f"{name}: first difference at row {int(np.argmin(same))}")
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            cli_summary = json.load(f)
        for k in WALL_FIELDS:
            self.assertGreater(result.summary.pop(k), 0.0, k)
            cli_summary.pop(k)
        self.assertEqual(result.summary, cli_summary)
        self.assertEqual(result.summary["overrides"],
                         [{"path": "controller.cruise_speed_mps", "value": "1.2"},
                          {"path": "simulation.duration_s", "value": "30"}])
        self.assertEqual(result.columns["trace.csv"]["xte"]["unit"], "m")
        self.assertEqual(sc.design_parameters["cruise_speed_mps"], 1.2)

    def test_a_feeding_run_has_the_estimate_and_phase_columns(self):
        result = furrow.run(furrow.load_scenario(scenario("mink_feeding"),
                                                 {"simulation.duration_s": 20}))
        t = result.trace
        self.assertEqual(len(t["feeding_phase"]), len(t["t"]))
        self.assertEqual(t["feeding_phase"][0], "approach")
        error = np.hypot(t["est_x"] - t["x"], t["est_y"] - t["y"])
        self.assertAlmostEqual(float(error.mean()), result.summary["localization"]["error_mean_m"],
                               delta=1e-12)
        frame = result.trace_frame()
        self.assertEqual(list(frame.columns), list(t))


class InputErrorTest(Temp):
    def test_a_bad_value_names_file_line_column_and_field(self):
        with open(scenario("lego_tractor"), encoding="utf-8") as f:
            lines = f.read().splitlines()
        k = next(i for i, l in enumerate(lines) if l.strip().startswith("cruise_speed_mps:"))
        col = lines[k].index("cruise_speed_mps") + 1
        lines[k] = lines[k].split(":")[0] + ": fast"
        bad = os.path.join(self.dir, "bad.yaml")
        with open(bad, "w", encoding="utf-8") as f:
            f.write("\n".join(lines).replace("../vehicles/", os.path.join(SOURCE, "config", "vehicles") + "/") + "\n")
        with self.assertRaises(furrow.InputError) as c:
            furrow.load_scenario(bad)
        e = c.exception
        self.assertIsInstance(e, ValueError)
        self.assertEqual(e.file, bad)
        self.assertEqual(e.line, k + 1)
        self.assertGreaterEqual(e.column, col)
        self.assertEqual(e.field, "controller.cruise_speed_mps")
        self.assertIn("fast", e.problem)
        validate = self.cli("validate", bad, check=False)
        self.assertEqual(validate.returncode, 2)
        self.assertEqual(validate.stderr.strip(), "error: " + str(e))

    def test_an_unknown_override_gets_did_you_mean(self):
        with self.assertRaises(furrow.InputError) as c:
            furrow.load_scenario(scenario("asubot_route"), {"controller.cruise_sped_mps": 1.0})
        self.assertEqual(c.exception.field, "controller.cruise_sped_mps")
        self.assertIn("did you mean 'cruise_speed_mps'?", c.exception.problem)

    def test_a_missing_file(self):
        with self.assertRaises(furrow.InputError) as c:
            furrow.load_scenario(os.path.join(self.dir, "none.yaml"))
        self.assertIn("cannot open", str(c.exception))

    def test_wrong_types(self):
        with self.assertRaises(TypeError):
            furrow.run("config/scenarios/lego_tractor.yaml")
        with self.assertRaises(TypeError):
            furrow.load_scenario(scenario("lego_tractor"), {"simulation.seed": object()})


class ModelTest(unittest.TestCase):
    def test_plant_derivatives_are_the_kinematic_bicycle(self):
        sc = furrow.load_scenario(scenario("lego_tractor"))
        L = sc.design_parameters["wheelbase_m"]
        p = furrow.plant(sc)
        self.assertEqual(p.num_states, 6)  # x, y, yaw, steer, speed, distance
        p.set_inputs({"speed_cmd_mps": 0.1, "steer_cmd_rad": 0.1})
        x = np.array([1.0, 2.0, 0.3, 0.1, 0.1, 0.0])
        xd = p.derivatives(0.0, x)
        self.assertAlmostEqual(xd[0], 0.1 * math.cos(0.3), places=15)
        self.assertAlmostEqual(xd[1], 0.1 * math.sin(0.3), places=15)
        self.assertAlmostEqual(xd[2], 0.1 * math.tan(0.1) / L, places=15)
        self.assertEqual(xd[3], 0.0)  # steer at its command
        self.assertEqual(xd[4], 0.0)  # speed at its command
        self.assertAlmostEqual(xd[5], 0.1, places=15)
        y = p.outputs(0.0, x)
        self.assertEqual((y["x_m"], y["y_m"], y["speed_mps"]), (1.0, 2.0, 0.1))
        with self.assertRaises(ValueError):
            p.derivatives(0.0, np.zeros(3))
        with self.assertRaises(KeyError):
            p.set_inputs({"speed": 1.0})

    def test_controller_steps_from_pose_samples(self):
        sc = furrow.load_scenario(scenario("lego_tractor"))
        c = furrow.controller(sc)
        u = c.step(0.0, pose=(0.0, 0.0, 0.0))
        self.assertGreater(u["speed_cmd_mps"], 0.0)
        self.assertLessEqual(u["speed_cmd_mps"], sc.design_parameters["cruise_speed_mps"])
        self.assertFalse(c.done)

    def test_path_tracker_steers_towards_the_route(self):
        for method in ("pure_pursuit", "stanley", "lateral_error", "line_segment", "heading_error"):
            tr = furrow.PathTracker(method, [(0.0, 0.0), (20.0, 0.0)], lookahead_m=1.0,
                                    wheelbase_m=1.2, steer_max_rad=0.5)
            left = tr.steer(5.0, 0.3, 0.0, 1.0)
            self.assertAlmostEqual(tr.lateral_error_m, 0.3, places=12, msg=method)
            self.assertLess(left, 0.0, method)          # left of the route: steer right
            self.assertGreaterEqual(left, -0.5, method)  # within the limit
            tr2 = furrow.PathTracker(method, [(0.0, 0.0), (20.0, 0.0)], lookahead_m=1.0,
                                     wheelbase_m=1.2)
            self.assertAlmostEqual(tr2.steer(5.0, 0.0, 0.0, 1.0), 0.0, places=12, msg=method)
        # Pure pursuit's law (Coulter), delta = atan(2 L sin(alpha) / D): the
        # target 1 m (the lookahead) along the line beyond the projection,
        # at (6, 0) from (5, 0.3), so D = sqrt(1.09), sin(alpha) = -0.3 / D.
        tr = furrow.PathTracker("pure_pursuit", [(0.0, 0.0), (20.0, 0.0)], lookahead_m=1.0,
                                wheelbase_m=1.2, steer_max_rad=1.5)
        D = math.hypot(1.0, 0.3)
        self.assertAlmostEqual(tr.steer(5.0, 0.3, 0.0, 1.0), math.atan(2 * 1.2 * (-0.3 / D) / D),
                               places=12)
        with self.assertRaises(ValueError):
            furrow.PathTracker("nope", [(0, 0), (1, 0)])
        with self.assertRaises(TypeError):
            furrow.PathTracker("stanley", [(0, 0), (1, 0)], gain=1.0)


class StudyTest(Temp):
    def test_run_study_writes_what_furrow_study_writes(self):
        study = os.path.join(SOURCE, "config", "studies", "asubot_speed_cg.yaml")
        py_out = os.path.join(self.dir, "py")
        summary = furrow.run_study(study, py_out, jobs=2)
        cli_out = os.path.join(self.dir, "cli")
        self.cli("study", study, "--out", cli_out, "--jobs", "1", "--quiet")
        self.assertIn("best", summary)
        written = sorted(os.path.basename(f) for f in summary["files"])
        self.assertIn("candidates.csv", written)
        for name in ("candidates.csv", "paths.csv", "route.csv", "summary.json", "speed_schedule.yaml"):
            a, b = os.path.join(py_out, name), os.path.join(cli_out, name)
            self.assertTrue(os.path.exists(b), name)
            with open(a, "rb") as fa, open(b, "rb") as fb:
                self.assertEqual(fa.read(), fb.read(), name)
        with self.assertRaises(furrow.InputError) as c:
            furrow.run_study(study, py_out, jobs=1)
        self.assertIn("--resume", str(c.exception))
        again = furrow.run_study(study, py_out, jobs=1, resume=True)
        self.assertEqual(again["best"], summary["best"])


class LcmLogTest(Temp):
    def test_read_a_run_log(self):
        out = os.path.join(self.dir, "run")
        log = os.path.join(self.dir, "run.lcmlog")
        self.cli("run", scenario("lego_tractor"), "--out", out, "--duration", "10", "--quiet",
                 "--lcm-log", log)
        channels = furrow.read_lcm_log(log)
        self.assertNotIn(None, channels)
        self.assertEqual(channels["FURROW_COMMAND"]["type"], "command_t")
        self.assertEqual(channels["FURROW_POSE"]["type"], "pose_t")
        cmd = channels["FURROW_COMMAND"]
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
        self.assertEqual(len(cmd["speed_cmd_mps"]), summary["control_firings"])
        self.assertEqual(cmd["speed_cmd_mps"].dtype, np.float64)
        # The trace's commanded speed at the log instants is the last
        # command sent by then.
        trace = read_trace_csv(os.path.join(out, "trace.csv"))
        sent = set(float(v) for v in cmd["speed_cmd_mps"])
        for v in trace["speed_cmd"][1:]:
            self.assertIn(float(v), sent)
        frames = furrow.read_lcm_log(log, channels=["FURROW_POSE"], as_frames=True)
        self.assertEqual(list(frames), ["FURROW_POSE"])
        frame = frames["FURROW_POSE"]
        self.assertEqual(frame.attrs["type"], "pose_t")
        np.testing.assert_array_equal(frame["x_m"].to_numpy(), channels["FURROW_POSE"]["x_m"])
        self.assertTrue((np.diff(frame["log_utime"].to_numpy()) >= 0).all())

    def test_a_damaged_log_names_the_offset(self):
        out = os.path.join(self.dir, "run")
        log = os.path.join(self.dir, "run.lcmlog")
        self.cli("run", scenario("lego_tractor"), "--out", out, "--duration", "2", "--quiet",
                 "--lcm-log", log)
        with open(log, "rb") as f:
            data = f.read()
        cut = os.path.join(self.dir, "cut.lcmlog")
        with open(cut, "wb") as f:
            f.write(data[:-5])
        with self.assertRaisesRegex(furrow.LcmLogError, r"cut\.lcmlog: byte [0-9]+: truncated event"):
            furrow.read_lcm_log(cut)
        junk = os.path.join(self.dir, "junk.lcmlog")
        with open(junk, "wb") as f:
            f.write(b"not an LCM log at all, just text")
        with self.assertRaisesRegex(furrow.LcmLogError, r"junk\.lcmlog: byte 0: sync word"):
            furrow.read_lcm_log(junk)


if __name__ == "__main__":
    FURROW, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]], verbosity=2)
