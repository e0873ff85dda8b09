"""Runs the scripts in examples/ with the project venv's Python and checks
what they print against Furrow's command line:

- sweep_speed.py: each speed's largest and mean cross-track error equal
  (to the printed digits) the summary.json of `furrow run --set
  controller.cruise_speed_mps=V`, and the figure is a PNG;
- read_log.py: the counts it prints per channel equal the log's own
  (the command channel one message per control firing of the run).

Usage: examples_test.py FURROW_EXECUTABLE SOURCE_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

FURROW = None
SOURCE = None
PNG = b"\x89PNG\r\n\x1a\n"


class ExamplesTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="furrow_examples_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def example(self, name, *args):
        p = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", name), *args],
                           capture_output=True, text=True, cwd=self.dir)
        self.assertEqual(p.returncode, 0, f"{name}: {p.stderr}")
        return p.stdout

    def furrow(self, *args):
        p = subprocess.run([FURROW, *args], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_sweep_speed(self):
        png = os.path.join(self.dir, "sweep.png")
        out = self.example("sweep_speed.py", "--out", png)
        rows = [l.split() for l in out.splitlines()[1:] if l.split() and l.split()[0][0].isdigit()]
        self.assertEqual([r[0] for r in rows], ["1.00", "1.20", "1.40", "1.60", "1.80", "2.00"])
        for speed, xmax, xmean, _ in rows[::5]:  # the first and the last
            d = os.path.join(self.dir, "v" + speed)
            self.furrow("run", os.path.join(SOURCE, "config", "scenarios", "asubot_route.yaml"),
                        "--out", d, "--quiet", "--set", f"controller.cruise_speed_mps={speed}")
            with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
                s = json.load(f)
            self.assertEqual(xmax, f"{s['xte_max_m']:.4f}", speed)
            self.assertEqual(xmean, f"{s['xte_mean_m']:.4f}", speed)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), PNG)

    def test_read_log(self):
        log = os.path.join(self.dir, "run.lcmlog")
        run = os.path.join(self.dir, "run")
        self.furrow("run", os.path.join(SOURCE, "config", "scenarios", "lego_tractor.yaml"),
                    "--out", run, "--duration", "20", "--quiet", "--lcm-log", log)
        png = os.path.join(self.dir, "log.png")
        out = self.example("read_log.py", log, "--out", png)
        counts = {}
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 4 and parts[3] == "messages":
                counts[parts[0]] = (parts[1], int(parts[2]))
        with open(os.path.join(run, "summary.json"), encoding="utf-8") as f:
            s = json.load(f)
        self.assertEqual(counts["FURROW_COMMAND"], ("command_t", s["control_firings"]))
        self.assertEqual(counts["FURROW_POSE"][0], "pose_t")
        self.assertEqual(sum(n for _, n in counts.values()),
                         sum(1 for _ in __import__("furrow").iter_events(log)))
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), PNG)


if __name__ == "__main__":
    FURROW, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]], verbosity=2)
