#!/usr/bin/env python3
"""Every shipped scenario and a shipped study through `furrow report`,
each report opened in headless Chromium.

Usage: report_render_test.py FURROW SOURCE_DIR OUT_DIR

Runs `furrow run` on every config/scenarios/*.yaml and `furrow study` on
config/studies/asubot_speed_cg.yaml (90 runs, under a second), writes
each directory's report.html with `furrow report`, and opens it in
Chromium (--headless --dump-dom --screenshot). A report passes when
Chromium logs no console message (no error, no uncaught exception), its
DOM has the expected headings and one <img> per figure the directory's
data calls for, every image is an inline PNG, nothing is loaded from
elsewhere, and the screenshot is a PNG of the window's size with
something drawn on it. The screenshots are kept in OUT_DIR/screenshots
(the run and study directories in OUT_DIR/work). A first page with a
deliberate script error checks that console errors are seen at all.

Chromium is required: without it the test fails and says how to install
it. Exit 0 when everything passes, 1 otherwise.
"""
import base64
import concurrent.futures
import csv
import glob
import html.parser
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

WINDOW = (1280, 2000)
CONSOLE = re.compile(r"CONSOLE|Uncaught")
# Scenarios left out of this test, with the reason (none today: `furrow
# run` needs no LCM peer unless --controller lcm is given).
SKIP = {}
# Figures each of these scenarios must have, whatever else its data has.
MUST_HAVE = {
    "lego_tractor": {"path", "time_series"},
    "lego_coverage": {"path", "time_series", "coverage"},
    "asubot_route": {"path", "time_series"},
    "mink_feeding": {"path", "time_series", "ekf", "radius", "feeding", "scene"},
    "mink_dual_tag": {"path", "time_series", "ekf", "radius", "feeding", "scene"},
}
STUDY = "asubot_speed_cg"


class Dom(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.headings = []
        self.imgs = []
        self.figure_ids = []
        self.external = []
        self.table_rows = {}
        self._open = []
        self._heading = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href"):
            v = a.get(key)
            if v is not None and not v.startswith(("data:", "#")):
                self.external.append(f"<{tag} {key}={v[:80]}>")
        if tag in ("link", "script", "iframe", "object", "embed") and (
                a.get("src") or a.get("href")):
            self.external.append(f"<{tag}>")
        if tag == "img":
            self.imgs.append(a.get("src", ""))
        elif tag == "figure" and a.get("id", "").startswith("fig-"):
            self.figure_ids.append(a["id"][4:])
        elif tag in ("h1", "h2"):
            self._heading = [tag, ""]
        elif tag == "table":
            self._open.append(a.get("id"))
        elif tag == "tr" and self._open and self._open[-1]:
            self.table_rows[self._open[-1]] = self.table_rows.get(self._open[-1], 0) + 1

    def handle_endtag(self, tag):
        if tag in ("h1", "h2") and self._heading:
            self.headings.append((self._heading[0], self._heading[1].strip()))
            self._heading = None
        elif tag == "table" and self._open:
            self._open.pop()

    def handle_data(self, data):
        if self._heading is not None:
            self._heading[1] += data


def png_info(data):
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", data[16:24])


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def chromium(exe, page, screenshot):
    """(dom, console lines, seconds) of `page` opened in headless Chromium."""
    with tempfile.TemporaryDirectory(prefix="furrow_chromium_") as profile:
        start = time.monotonic()
        p = subprocess.run(
            [exe, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
             "--v=0", f"--user-data-dir={profile}", "--no-first-run",
             "--hide-scrollbars", f"--window-size={WINDOW[0]},{WINDOW[1]}",
             f"--screenshot={screenshot}", "--dump-dom", "file://" + os.path.abspath(page)],
            capture_output=True, text=True, timeout=120)
        took = time.monotonic() - start
    console = [line for line in p.stderr.splitlines() if CONSOLE.search(line)]
    if p.returncode != 0:
        console.append(f"chromium exit {p.returncode}: {p.stderr[-2000:]}")
    return p.stdout, console, took


def run(cmd, timeout=300):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def trace_header(d):
    with open(os.path.join(d, "trace.csv"), newline="") as f:
        return next(csv.reader(f))


def expected_run_figures(d):
    """The figures a run directory's data calls for (the rules of
    scripts/plot_run.py, restated)."""
    h = set(trace_header(d))
    want = {"path", "time_series"}
    if {"est_x", "est_y", "est_yaw", "est_var_x", "est_var_y", "est_var_yaw",
            "est_cov_xy"} <= h:
        want.add("ekf")
    if {"radius_used", "radius_sigma", "radius_passes"} <= h:
        want.add("radius")
    for f, name in (("coverage.json", "coverage"), ("feeding.csv", "feeding"),
                    ("scene.json", "scene")):
        if os.path.isfile(os.path.join(d, f)):
            want.add(name)
    return want


def check_report(name, d, kind, want, chromium_exe, shots, candidates=None):
    """Problems found in d/report.html (a list of strings) and timings."""
    problems = []
    page = os.path.join(d, "report.html")
    if not os.path.isfile(page):
        return [f"{page}: not written"], 0.0
    with open(page, encoding="utf-8") as f:
        text = f.read()
    shot = os.path.join(shots, f"{name}.png")
    if os.path.exists(shot):
        os.remove(shot)
    dom_text, console, took = chromium(chromium_exe, page, shot)
    for line in console:
        problems.append(f"console: {line.strip()[:300]}")
    dom = Dom()
    dom.feed(dom_text)
    title = ("Run " if kind == "run" else "Study ") + name
    if ("h1", title) not in dom.headings:
        problems.append(f"no <h1>{title}</h1> in the DOM (headings: {dom.headings[:6]})")
    sections = ["Figures", "Summary"] + (["Candidates"] if kind == "study" else [])
    for s in sections:
        if ("h2", s) not in dom.headings:
            problems.append(f"no <h2>{s}</h2> in the DOM")
    if len(dom.imgs) != len(want):
        problems.append(f"{len(dom.imgs)} <img> in the DOM, expected {len(want)} "
                        f"({', '.join(sorted(want))}); figures: {dom.figure_ids}")
    if set(dom.figure_ids) != set(want):
        problems.append(f"figures {sorted(dom.figure_ids)}, expected {sorted(want)}")
    for src in dom.imgs:
        prefix = "data:image/png;base64,"
        if not src.startswith(prefix):
            problems.append(f"an image that is not an inline PNG: {src[:60]}")
            continue
        info = png_info(base64.b64decode(src[len(prefix):]))
        if info is None or info[0] < 300 or info[1] < 300:
            problems.append(f"an inline image that is not a PNG of at least 300 x 300: {info}")
    if dom.external:
        problems.append(f"loads from elsewhere: {dom.external[:5]}")
    if "<script" in text:
        problems.append("report.html has a <script>")
    if candidates is not None and dom.table_rows.get("candidates") != candidates + 1:
        problems.append(f"candidates table has {dom.table_rows.get('candidates')} rows, "
                        f"expected {candidates} and a header")
    if not os.path.isfile(shot):
        problems.append(f"{shot}: no screenshot")
    else:
        with open(shot, "rb") as f:
            data = f.read()
        if png_info(data) != WINDOW:
            problems.append(f"{shot}: {png_info(data)}, expected a PNG of {WINDOW}")
        if len(data) < 30000:  # a blank page is a few kB
            problems.append(f"{shot}: {len(data)} bytes: nothing drawn?")
    return problems, took


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 1
    furrow, source, out = argv
    chromium_exe = find_chromium()
    if chromium_exe is None:
        print("report_render_test: FAILED: no Chromium (looked for chromium, chromium-browser, "
              "google-chrome on PATH): install it with `apt-get install chromium` "
              "(scripts/install_deps.sh does)", file=sys.stderr)
        return 1
    work = os.path.join(out, "work")
    shots = os.path.join(out, "screenshots")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.makedirs(shots, exist_ok=True)
    t0 = time.monotonic()
    failures = []

    # The console check itself: a page with a script error must be caught.
    canary = os.path.join(work, "canary.html")
    with open(canary, "w") as f:
        f.write("<!DOCTYPE html><html><body><h1>canary</h1>"
                "<script>no_such_function();</script></body></html>")
    _, console, _ = chromium(chromium_exe, canary, os.path.join(work, "canary.png"))
    if not any("Uncaught" in line for line in console):
        failures.append("canary: a page with a script error logged no console error: the "
                        "console check does not work with this Chromium")

    scenarios = sorted(glob.glob(os.path.join(source, "config", "scenarios", "*.yaml")))
    jobs = []
    for path in scenarios:
        name = os.path.splitext(os.path.basename(path))[0]
        if name in SKIP:
            print(f"{name}: skipped: {SKIP[name]}")
            continue
        d = os.path.join(work, name)
        r = run([furrow, "run", path, "--out", d, "--quiet"])
        if r.returncode != 0:
            failures.append(f"{name}: furrow run exit {r.returncode}: {r.stderr[-1000:]}")
            continue
        jobs.append((name, d, "run"))
    for name in MUST_HAVE:
        if not any(j[0] == name for j in jobs):
            failures.append(f"{name}: not among the scenarios run")
    study = os.path.join(work, STUDY)
    r = run([furrow, "study", os.path.join(source, "config", "studies", STUDY + ".yaml"),
             "--out", study, "--jobs", "2", "--quiet"])
    if r.returncode != 0:
        failures.append(f"{STUDY}: furrow study exit {r.returncode}: {r.stderr[-1000:]}")
    else:
        jobs.append((STUDY, study, "study"))
    t_sim = time.monotonic() - t0

    def one(job):
        name, d, kind = job
        start = time.monotonic()
        r = run([furrow, "report", d], timeout=600)
        took_report = time.monotonic() - start
        if r.returncode != 0:
            return name, [f"furrow report exit {r.returncode}: {r.stderr[-2000:]}"], took_report, 0
        if "Traceback" in r.stderr:
            return name, [f"furrow report printed a traceback: {r.stderr[-2000:]}"], took_report, 0
        candidates = None
        if kind == "run":
            want = expected_run_figures(d)
            missing = MUST_HAVE.get(name, set()) - want
            if missing:
                return name, [f"the run wrote no data for {sorted(missing)}"], took_report, 0
        else:
            want = {"paths", "viable_map", "boxplot_xte_max_m", "boxplot_cost"}
            with open(os.path.join(d, "candidates.csv"), newline="") as f:
                candidates = sum(1 for _ in csv.reader(f)) - 1
        problems, took = check_report(name, d, kind, want, chromium_exe, shots, candidates)
        return name, problems, took_report, took

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for name, problems, took_report, took_chromium in pool.map(one, jobs):
            status = "ok" if not problems else "FAILED"
            print(f"{name}: {status} (report {took_report:.1f} s, chromium {took_chromium:.1f} s)")
            failures += [f"{name}: {p}" for p in problems]
    print(f"{len(jobs)} reports, runs and study {t_sim:.1f} s, total "
          f"{time.monotonic() - t0:.1f} s; screenshots in {shots}")
    if failures:
        print("report_render_test: FAILED:\n  " + "\n  ".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
