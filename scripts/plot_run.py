#!/usr/bin/env python3
"""Plots one run written by `furrow run SCENARIO --out DIR`.

Usage: scripts/plot_run.py DIR [--out PLOTDIR]

`furrow plot DIR` runs this on a run directory (one with trace.csv) with
the Python of the plotting venv (scripts/setup_plot_env.sh). Reads
DIR/trace.csv (columns by name), and summary.json, route.csv,
columns.json, coverage.json, feeding.csv and scene.json where present, and
writes PNG figures into PLOTDIR (default DIR/plots), each only where its
data is:

  path.png         the path over the planned route (route.csv), coloured
                   by |cross-track error|, the worst point marked with its
                   time, error and route segment.
  time_series.png  over time: cross-track error; speed and steer, actual
                   and commanded; roll and payload where the model has
                   them (columns present and not all zero).
  ekf.png          EKF controller (est_* columns): the estimate against the
                   true path with 2-sigma covariance ellipses at intervals,
                   the corrections by kind (where the counters
                   landmark_updates, wall_updates, tag_updates,
                   gnss_updates, rejected increase), and the position
                   error against its 2-sigma bound over time.
  radius.png       tag readers (radius_used, radius_sigma, radius_passes):
                   the rolling-radius estimate with its 2-sigma band
                   against the true radius (mean of the rear wheels'),
                   the tag passes marked.
  coverage.png     coverage.json: worked, overlapped and missed cells.
  feeding.png      feeding.csv: each portion's landing error against its
                   placement tolerance, success marked.
  scene.png        scene.json: top and side views at the first feeding
                   stop (plot_study.plot_scene).

Prints each written file's path on stdout; notes on skipped figures go to
stderr. Exit code 2 on a missing or malformed run directory (the message
names the file, line and column), 3 on an internal error.
"""
import argparse
import json
import math
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from plot_study import (StudyError, import_plotting, plot_scene,  # noqa: E402
                        read_csv, read_json, save_figure, shorten)

EXIT_USER_ERROR = 2
EXIT_INTERNAL = 3

# The units of trace.csv's columns, for axis labels where columns.json is
# absent (it is the authority when present).
TRACE_UNITS = {
    "t": "s", "x": "m", "y": "m", "yaw": "rad", "speed": "m/s", "steer": "rad",
    "xte": "m", "speed_cmd": "m/s", "steer_cmd": "rad", "distance": "m",
    "lateral_speed": "m/s", "yaw_rate": "rad/s", "roll": "rad", "mass": "kg",
    "payload": "kg", "rear_left_wheel_angle": "rad", "rear_right_wheel_angle": "rad",
    "rear_left_radius": "m", "rear_right_radius": "m", "clearance": "m", "penetration": "m",
    "est_x": "m", "est_y": "m", "est_yaw": "rad", "est_var_x": "m²",
    "est_var_y": "m²", "est_var_yaw": "rad²", "est_cov_xy": "m²",
    "radius_used": "m", "radius_sigma": "m",
}
EKF_COLUMNS = ("est_x", "est_y", "est_yaw", "est_var_x", "est_var_y", "est_var_yaw",
               "est_cov_xy")
RADIUS_COLUMNS = ("radius_used", "radius_sigma", "radius_passes")
# The EKF's cumulative correction counters: label and marker of each kind.
CORRECTIONS = (
    ("landmark_updates", "landmark", "o", "tab:blue"),
    ("wall_updates", "wall", "s", "tab:green"),
    ("tag_updates", "tag", "^", "tab:purple"),
    ("gnss_updates", "GNSS", "D", "tab:orange"),
    ("rejected", "rejected", "x", "tab:red"),
)
FEEDING_COLUMNS = ("portion", "row", "target_s_m", "landed_s_m", "error_m", "tolerance_m",
                   "success")
COVERAGE_COLOURS = {0: "#ffffff", 1: "#d62728", 2: "#8fd18f", 3: "#ff9f1c"}
COVERAGE_NAMES = {0: "outside", 1: "missed", 2: "worked", 3: "overlapped"}
MAX_IMAGE_CELLS = 1200  # coverage image: at most this many pixels a side


QUIET = False  # report.py --quiet: no notes


def note(text):
    if not QUIET:
        print(f"plot_run: {text}", file=sys.stderr)


# --------------------------------------------------------------------------
# The directory


RUN_FILES = ("trace.csv", "summary.json")
STUDY_FILES = ("summary.json", "runs.csv", "candidates.csv")


def classify_directory(directory):
    """'run' (trace.csv: `furrow run --out DIR`) or 'study' (summary.json
    and runs.csv: `furrow study --out DIR`); anything else is a StudyError
    naming the directory and the files looked for."""
    if not os.path.exists(directory):
        raise StudyError(f"{directory}: no such directory (expected a run directory from "
                         "`furrow run SCENARIO --out DIR` or a study directory from "
                         "`furrow study STUDY --out DIR`)")
    if not os.path.isdir(directory):
        raise StudyError(f"{directory}: not a directory")

    def has(f):
        return os.path.isfile(os.path.join(directory, f))

    if has("runs.csv") and has("summary.json"):
        return "study"
    if has("trace.csv"):
        return "run"
    found = sorted(os.listdir(directory))
    raise StudyError(
        f"{directory}: neither a run directory (looked for {', '.join(RUN_FILES)}, written by "
        f"`furrow run SCENARIO --out DIR`) nor a study directory (looked for "
        f"{', '.join(STUDY_FILES)}, written by `furrow study STUDY --out DIR`); it holds "
        + (shorten(", ".join(found), 200) if found else "nothing"))


class Run:
    """A run directory's files, read and checked."""

    def __init__(self, directory):
        self.dir = directory
        if classify_directory(directory) != "run":
            raise StudyError(f"{directory}: a study directory, not a run (use plot_study.py)")
        self.np = import_plotting()[0]
        p = self.path
        self.summary = read_json(p("summary.json")) if os.path.isfile(p("summary.json")) else {}
        self.trace = read_csv(p("trace.csv"), ("t", "x", "y"))
        if len(self.trace) == 0:
            raise StudyError(f"{p('trace.csv')}: no rows (a header only)")
        self.units = dict(TRACE_UNITS)
        self.meanings = {}
        self.columns_json = None
        if os.path.isfile(p("columns.json")):
            self.columns_json = read_json(p("columns.json"))
            for name, spec in (self.columns_json.get("trace.csv") or {}).items():
                if isinstance(spec, dict):
                    if isinstance(spec.get("unit"), str):
                        self.units[name] = spec["unit"]
                    if isinstance(spec.get("meaning"), str):
                        self.meanings[name] = spec["meaning"]
        self.route = read_csv(p("route.csv"), ("x_m", "y_m")) if os.path.isfile(
            p("route.csv")) else None
        self.feeding = read_csv(p("feeding.csv"), FEEDING_COLUMNS) if os.path.isfile(
            p("feeding.csv")) else None
        self._cache = {}
        self.name = str(self.summary.get("scenario") or os.path.basename(
            os.path.normpath(directory)))

    def path(self, name):
        return os.path.join(self.dir, name)

    def has(self, *columns):
        return all(self.trace.has(c) for c in columns)

    def col(self, name):
        """A trace.csv column as a float array ('nan' is NaN); a cell that
        is not a number is a StudyError naming the file, line and column."""
        if name not in self._cache:
            np = self.np
            try:
                values = np.array(self.trace.text(name), dtype=float)
            except ValueError:
                values = np.array(self.trace.floats(name), dtype=float)  # raises, located
            self._cache[name] = values
        return self._cache[name]

    def label(self, name, what=None):
        unit = self.units.get(name, "")
        text = what or name.replace("_", " ")
        return f"{text} [{unit}]" if unit else text

    def informative(self, name):
        """The column is present and has a finite value that is not zero."""
        if not self.trace.has(name):
            return False
        v = self.col(name)
        fin = v[self.np.isfinite(v)]
        return fin.size > 0 and bool(self.np.any(fin != 0.0))

    def title(self, what):
        return f"{self.name}: {what}"


def increases(np, counter):
    """Indices k at which a cumulative counter is larger than at k - 1 (the
    instants of new events); NaN samples are skipped over."""
    c = np.asarray(counter, dtype=float)
    idx = np.flatnonzero(np.isfinite(c))
    if idx.size < 2:
        return np.array([], dtype=int)
    v = c[idx]
    return idx[1:][v[1:] > v[:-1]]


def worst_point(np, xte):
    """Index of the largest |xte| (NaN ignored), or None."""
    a = np.abs(np.asarray(xte, dtype=float))
    if not np.any(np.isfinite(a)):
        return None
    return int(np.nanargmax(a))


def ellipse_axes(var_x, var_y, cov_xy):
    """The 2-sigma ellipse of a 2x2 covariance: (semi-major, semi-minor,
    angle of the major axis in rad from +x)."""
    a, b, c = var_x, var_y, cov_xy
    mean = 0.5 * (a + b)
    r = math.hypot(0.5 * (a - b), c)
    l1, l2 = mean + r, max(mean - r, 0.0)
    return 2.0 * math.sqrt(max(l1, 0.0)), 2.0 * math.sqrt(l2), 0.5 * math.atan2(2.0 * c, a - b)


def read_coverage(np, path):
    """coverage.json as (cells[ny, nx] of uint8, x0, y0, cell_m, legend)."""
    c = read_json(path)
    for key in ("origin_m", "cell_m", "nx", "ny", "rows"):
        if key not in c:
            raise StudyError(f"{path}: missing key '{key}'")
    origin = c["origin_m"]
    if (not isinstance(origin, list) or len(origin) != 2
            or not all(isinstance(v, (int, float)) for v in origin)):
        raise StudyError(f"{path}: 'origin_m' is {shorten(json.dumps(origin), 40)}, "
                         "expected [x0, y0] in m")
    cell = c["cell_m"]
    if not isinstance(cell, (int, float)) or not cell > 0:
        raise StudyError(f"{path}: 'cell_m' is {cell!r}, expected a size > 0 in m")
    nx, ny = c["nx"], c["ny"]
    for key, v in (("nx", nx), ("ny", ny)):
        if not isinstance(v, int) or isinstance(v, bool) or v < 1:
            raise StudyError(f"{path}: '{key}' is {v!r}, expected an integer >= 1")
    rows = c["rows"]
    if not isinstance(rows, list) or len(rows) != ny:
        n = len(rows) if isinstance(rows, list) else type(rows).__name__
        raise StudyError(f"{path}: 'rows' has {n} entries, expected ny = {ny} strings")
    legend = c.get("legend") or {}
    if not isinstance(legend, dict):
        raise StudyError(f"{path}: 'legend' is not an object")
    allowed = {int(k) for k in legend if str(k).isdigit()} or set(COVERAGE_NAMES)
    for j, row in enumerate(rows):
        if not isinstance(row, str) or len(row) != nx:
            got = f"{len(row)} characters" if isinstance(row, str) else type(row).__name__
            raise StudyError(f"{path}: rows[{j}] has {got}, expected nx = {nx} digits")
    cells = np.frombuffer("".join(rows).encode("ascii", "replace"), dtype=np.uint8) - 48
    bad = np.flatnonzero(~np.isin(cells, list(allowed)))
    if bad.size:
        j, i = divmod(int(bad[0]), nx)
        raise StudyError(f"{path}: rows[{j}][{i}] is '{rows[j][i]}', expected one of the "
                         f"legend's digits {', '.join(str(v) for v in sorted(allowed))}")
    return cells.reshape(ny, nx), float(origin[0]), float(origin[1]), float(cell), legend


def downsample_mode(np, cells, factor, categories=4):
    """Blocks of factor x factor cells to one: the most frequent category
    (ties to the lower value); the edges are padded with 0 (outside)."""
    if factor <= 1:
        return cells
    ny, nx = cells.shape
    py, px = -ny % factor, -nx % factor
    padded = np.pad(cells, ((0, py), (0, px)), constant_values=0)
    by, bx = padded.shape[0] // factor, padded.shape[1] // factor
    blocks = padded.reshape(by, factor, bx, factor)
    counts = np.stack([(blocks == v).sum(axis=(1, 3)) for v in range(categories)])
    return counts.argmax(axis=0).astype(np.uint8)


# --------------------------------------------------------------------------
# Figures


class Figures:
    """Draws a run's figures into out_dir; `written` lists (path, caption)."""

    def __init__(self, run, out_dir, echo=True):
        self.r = run
        self.out = out_dir
        self.echo = echo
        self.np, self.mpl, self.plt = import_plotting()
        self.written = []
        self.skipped = []

    def skip(self, name, why):
        self.skipped.append((name, why))
        note(f"{name} skipped: {why}")

    def save(self, fig, name, caption):
        path = os.path.join(self.out, name)
        save_figure(self.plt, fig, path)
        self.written.append((path, caption))
        if self.echo:
            print(path, flush=True)

    def all(self):
        self.path()
        self.time_series()
        self.ekf()
        self.radius()
        self.coverage()
        self.feeding()
        self.scene()
        return self.written

    def _route(self, ax):
        r = self.r
        if r.route is None or len(r.route) < 2:
            return False
        ax.plot(r.route.floats("x_m"), r.route.floats("y_m"), color="black", ls="--",
                lw=1.0, zorder=2, label="planned route")
        return True

    # -- path.png --

    def path(self):
        np, plt, r = self.np, self.plt, self.r
        from matplotlib.collections import LineCollection
        x, y = r.col("x"), r.col("y")
        ok = np.isfinite(x) & np.isfinite(y)
        if ok.sum() < 2:
            self.skip("path.png", "trace.csv has fewer than 2 finite (x, y) points")
            return
        fig, ax = plt.subplots(figsize=(9, 7))
        has_route = self._route(ax)
        xte = r.col("xte") if r.trace.has("xte") else np.full(len(x), np.nan)
        k = worst_point(np, xte)
        pts = np.column_stack([x, y])
        if k is None:
            ax.plot(x, y, color="tab:blue", lw=1.4, zorder=3, label="path")
            caption = "The path (no cross-track error: no route to follow)."
        else:
            axte = np.abs(xte)
            seg = np.stack([pts[:-1], pts[1:]], axis=1)
            val = np.nanmax(np.vstack([axte[:-1], axte[1:]]), axis=0)
            good = np.isfinite(seg).all(axis=(1, 2)) & np.isfinite(val)
            hi = float(np.nanmax(axte)) or 1.0
            norm = self.mpl.colors.Normalize(0.0, hi)
            lc = LineCollection(seg[good], cmap="plasma", norm=norm, linewidths=2.0, zorder=3,
                                capstyle="round")
            lc.set_array(val[good])
            ax.add_collection(lc)
            cbar = fig.colorbar(lc, ax=ax, shrink=0.85)
            cbar.set_label(r.label("xte", "|cross-track error|"))
            t = r.col("t")
            seg_text = ""
            if r.trace.has("segment"):
                s = r.col("segment")[k]
                seg_text = f"\nsegment {int(s)}" if math.isfinite(s) else ""
            ax.scatter([x[k]], [y[k]], marker="*", s=260, color="red", edgecolors="black",
                       zorder=5, label="largest |xte|")
            # The label goes towards the middle of the path, inside the axes.
            mx, my = np.nanmean(x), np.nanmean(y)
            dx = -110 if x[k] > mx else 20
            dy = -50 if y[k] > my else 25
            ax.annotate(f"t = {t[k]:.2f} s\nxte = {xte[k]:+.3f} m{seg_text}", (x[k], y[k]),
                        xytext=(dx, dy), textcoords="offset points", fontsize="small",
                        bbox=dict(boxstyle="round", fc="white", ec="0.5", alpha=0.9),
                        arrowprops=dict(arrowstyle="->", color="0.3"), zorder=6)
            caption = (f"The path coloured by |cross-track error|; the largest, "
                       f"{abs(xte[k]):.3f} m at t = {t[k]:.2f} s{seg_text.replace(chr(10), ', ')}, "
                       "is starred.")
        first = int(np.flatnonzero(ok)[0])
        ax.scatter([x[first]], [y[first]], marker="o", s=50, color="white",
                   edgecolors="black", zorder=4, label="start")
        if not has_route:
            note("path.png: no route.csv: the planned route is not drawn")
        ax.autoscale_view()
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(r.label("x"))
        ax.set_ylabel(r.label("y"))
        ax.set_title(r.title("path" + (" over the planned route" if has_route else "")))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        self.save(fig, "path.png", caption)

    # -- time_series.png --

    def time_series(self):
        np, plt, r = self.np, self.plt, self.r
        t = r.col("t")
        panels = []
        if r.informative("xte") or (r.trace.has("xte") and np.isfinite(r.col("xte")).any()):
            panels.append(("xte", [("xte", "cross-track error", "-")]))
        for name, what in (("speed", "speed"), ("steer", "steer")):
            lines = []
            if r.trace.has(name):
                lines.append((name, "actual", "-"))
            if r.informative(f"{name}_cmd"):
                lines.append((f"{name}_cmd", "commanded", "--"))
            if lines:
                panels.append((name, lines))
        if r.informative("roll"):
            panels.append(("roll", [("roll", "roll", "-")]))
        if r.informative("payload"):
            panels.append(("payload", [("payload", "payload", "-")]))
        if not panels:
            self.skip("time_series.png", "trace.csv has none of xte, speed, steer, roll, payload")
            return
        fig, axes = plt.subplots(len(panels), 1, figsize=(10, 2.2 * len(panels) + 0.8),
                                 sharex=True, squeeze=False, layout="constrained")
        axes = axes[:, 0]
        for ax, (unit_col, lines) in zip(axes, panels):
            for col, what, ls in lines:
                ax.plot(t, r.col(col), ls=ls, lw=1.1, label=what)
            ax.set_ylabel(r.label(unit_col))
            ax.grid(True, alpha=0.3)
            if len(lines) > 1:
                ax.legend(loc="best", fontsize="x-small")
        if panels[0][0] == "xte" and r.trace.has("segment"):
            s = r.col("segment")
            changes = increases(np, s)
            if 0 < changes.size <= 60:
                for k in changes:
                    axes[0].axvline(t[k], color="0.6", lw=0.5, ls=":")
                axes[0].set_title("dotted: a new route segment", fontsize="x-small", loc="right")
        axes[-1].set_xlabel(r.label("t", "time"))
        fig.suptitle(r.title("over time"))
        names = ", ".join(p[0] for p in panels)
        self.save(fig, "time_series.png", f"Over time: {names} (commanded dashed).")

    # -- ekf.png --

    def ekf(self):
        np, plt, r = self.np, self.plt, self.r
        from matplotlib.patches import Ellipse
        missing = [c for c in EKF_COLUMNS if not r.trace.has(c)]
        if missing:
            self.skip("ekf.png", f"no EKF estimate in trace.csv (no {', '.join(missing)})")
            return
        t, x, y = r.col("t"), r.col("x"), r.col("y")
        ex, ey = r.col("est_x"), r.col("est_y")
        vx, vy, cxy = r.col("est_var_x"), r.col("est_var_y"), r.col("est_cov_xy")
        have = np.isfinite(ex) & np.isfinite(ey)
        if have.sum() < 2:
            self.skip("ekf.png", "the est_x, est_y columns have fewer than 2 finite values")
            return
        fig = plt.figure(figsize=(10, 10.5))
        grid = fig.add_gridspec(3, 1, height_ratios=[3.2, 1.4, 1.0], hspace=0.35)
        ax = fig.add_subplot(grid[0])
        ax_err = fig.add_subplot(grid[1])
        ax_ev = fig.add_subplot(grid[2], sharex=ax_err)
        ax.plot(x, y, color="black", lw=1.2, label="true path", zorder=3)
        ax.plot(ex, ey, color="tab:blue", lw=1.0, ls="--", label="estimate", zorder=4)

        # 2-sigma ellipses at about 25 instants, magnified when they would
        # be too small to see against the path's extent.
        idx = np.flatnonzero(have & np.isfinite(vx) & np.isfinite(vy) & np.isfinite(cxy))
        extent = max(np.nanmax(x) - np.nanmin(x), np.nanmax(y) - np.nanmin(y), 1e-9)
        scale = 1.0
        if idx.size:
            picks = idx[np.linspace(0, idx.size - 1, min(25, idx.size)).astype(int)]
            axes_ = [ellipse_axes(vx[k], vy[k], cxy[k]) for k in picks]
            typical = float(np.median([a for a, _, _ in axes_])) or 1e-12
            if typical < 0.01 * extent:
                scale = 10 ** math.floor(math.log10(0.015 * extent / typical))
            for k, (a, b, ang) in zip(picks, axes_):
                ax.add_patch(Ellipse((ex[k], ey[k]), 2 * a * scale, 2 * b * scale,
                                     angle=math.degrees(ang), fill=False, ec="tab:blue",
                                     lw=0.8, alpha=0.8, zorder=5))
            ax.plot([], [], color="tab:blue", lw=0.8,
                    label="2σ ellipse" + (f" (×{scale:g})" if scale != 1 else ""))

        events = []
        for col, what, marker, colour in CORRECTIONS:
            if not r.trace.has(col):
                continue
            counter = r.col(col)
            ks = increases(np, counter)
            # The counter is sampled at the log instants: several
            # corrections may fall between two of them.
            finite = counter[np.isfinite(counter)]
            total = int(finite[-1] - finite[0]) if finite.size else int(ks.size)
            events.append((what, marker, colour, ks, total))
            if ks.size:
                where = f"{total} at {ks.size} log instants"
                ax.scatter(ex[ks], ey[ks], marker=marker, s=14, color=colour, alpha=0.7,
                           linewidths=0.8 if marker == "x" else 0, zorder=6,
                           label=f"{what} corrections ({where})" if what != "rejected"
                           else f"rejected measurements ({where})")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(r.label("x"))
        ax.set_ylabel(r.label("y"))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="x-small")
        ax.set_title(r.title("EKF estimate against the true path"))

        err = np.hypot(ex - x, ey - y)
        bound = np.array([ellipse_axes(a, b, c)[0] if np.isfinite([a, b, c]).all() else np.nan
                          for a, b, c in zip(vx, vy, cxy)])
        ax_err.plot(t, err, color="black", lw=1.0, label="position error |estimate − truth|")
        ax_err.plot(t, bound, color="tab:blue", lw=1.0, ls="--",
                    label="2σ (major semi-axis of the ellipse)")
        ax_err.set_ylabel("position error [m]")
        ax_err.grid(True, alpha=0.3)
        ax_err.legend(loc="upper right", fontsize="x-small")
        plt.setp(ax_err.get_xticklabels(), visible=True)

        names = []
        for row, (what, marker, colour, ks, total) in enumerate(events):
            names.append(f"{what} ({total})")
            if ks.size:
                ax_ev.scatter(t[ks], np.full(ks.size, row), marker="|" if marker != "x" else "x",
                              s=60, color=colour, linewidths=1.0)
        ax_ev.set_yticks(range(len(events)))
        ax_ev.set_yticklabels(names, fontsize="x-small")
        ax_ev.set_ylim(-0.6, len(events) - 0.4)
        ax_ev.set_xlabel(r.label("t", "time"))
        ax_ev.set_title("corrections over time", fontsize="small")
        ax_ev.grid(True, axis="x", alpha=0.3)
        counts = ", ".join(names) if names else "no correction counters"
        self.save(fig, "ekf.png",
                  f"EKF estimate against the true path, 2σ ellipses"
                  f"{f' magnified ×{scale:g}' if scale != 1 else ''}; corrections: {counts}.")

    # -- radius.png --

    def radius(self):
        np, plt, r = self.np, self.plt, self.r
        missing = [c for c in RADIUS_COLUMNS if not r.trace.has(c)]
        if missing:
            self.skip("radius.png", f"no radius estimate in trace.csv (no {', '.join(missing)})")
            return
        t, used, sigma = r.col("t"), r.col("radius_used"), r.col("radius_sigma")
        if not np.isfinite(used).any():
            self.skip("radius.png", "radius_used has no finite value")
            return
        truth = None
        if r.has("rear_left_radius", "rear_right_radius"):
            truth = 0.5 * (r.col("rear_left_radius") + r.col("rear_right_radius"))
            if not np.isfinite(truth).any():
                truth = None
        passes = increases(np, r.col("radius_passes"))
        fig, axes = plt.subplots(2 if truth is not None else 1, 1, figsize=(10, 7),
                                 sharex=True, squeeze=False)
        ax = axes[0, 0]
        band = np.where(np.isfinite(sigma), 2.0 * sigma, np.nan)
        ax.fill_between(t, used - band, used + band, color="tab:blue", alpha=0.2, lw=0,
                        label="±2σ")
        ax.plot(t, used, color="tab:blue", lw=1.2, label="radius used (estimate)")
        if truth is not None:
            ax.plot(t, truth, color="black", lw=1.0, ls="--",
                    label="true radius (mean of the rear wheels)")
        for k, tk in enumerate(t[passes]):
            for a in axes[:, 0]:
                a.axvline(tk, color="tab:purple", lw=0.6, alpha=0.6,
                          label="tag pass" if (k == 0 and a is ax) else None)
        ax.set_ylabel(r.label("radius_used", "rolling radius"))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="x-small")
        ax.set_title(r.title(f"rolling-radius estimate ({passes.size} tag passes)"))
        if truth is not None:
            e = axes[1, 0]
            err = (used - truth) * 1000.0
            e.fill_between(t, -band * 1000.0, band * 1000.0, color="tab:blue", alpha=0.2,
                           lw=0, label="±2σ")
            e.plot(t, err, color="tab:blue", lw=1.0, label="used − true")
            e.axhline(0.0, color="black", lw=0.6)
            e.set_ylabel("radius error [mm]")
            e.grid(True, alpha=0.3)
            e.legend(loc="best", fontsize="x-small")
        axes[-1, 0].set_xlabel(r.label("t", "time"))
        self.save(fig, "radius.png",
                  f"The rolling radius used with its ±2σ band"
                  f"{' against the true radius' if truth is not None else ''}; "
                  f"{passes.size} tag passes marked.")

    # -- coverage.png --

    def coverage(self):
        np, plt, r = self.np, self.plt, self.r
        path = r.path("coverage.json")
        if not os.path.isfile(path):
            self.skip("coverage.png", "no coverage.json")
            return
        from matplotlib.colors import BoundaryNorm, ListedColormap
        from matplotlib.patches import Patch
        cells, x0, y0, c, legend = read_coverage(np, path)
        ny, nx = cells.shape
        factor = max(1, math.ceil(max(nx, ny) / MAX_IMAGE_CELLS))
        image = downsample_mode(np, cells, factor)
        counts = np.bincount(cells.ravel(), minlength=4)
        names = dict(COVERAGE_NAMES)
        for k, v in legend.items():
            if str(k).isdigit() and isinstance(v, str):
                names[int(k)] = v
        cmap = ListedColormap([COVERAGE_COLOURS.get(v, "#999999") for v in range(4)])
        fig, ax = plt.subplots(figsize=(10, 7))
        ax.imshow(image, origin="lower", cmap=cmap, norm=BoundaryNorm(np.arange(-0.5, 4.5), 4),
                  extent=[x0, x0 + image.shape[1] * factor * c, y0,
                          y0 + image.shape[0] * factor * c],
                  interpolation="nearest", aspect="equal")
        ax.plot(r.col("x"), r.col("y"), color="black", lw=0.4, alpha=0.6)
        # summary.json's worked area counts the overlapped cells too: the
        # legend says "worked once" for the cells of one pass only.
        area = {v: counts[v] * c * c for v in range(len(counts))}
        label = {2: f"{names[2]} once: {area.get(2, 0.0):.2f} m² (worked in all: "
                    f"{area.get(2, 0.0) + area.get(3, 0.0):.2f} m²)",
                 3: f"{names[3]}: {area.get(3, 0.0):.2f} m²",
                 1: f"{names[1]}: {area.get(1, 0.0):.2f} m²"}
        handles = [Patch(facecolor=COVERAGE_COLOURS[v], edgecolor="0.3", label=label[v])
                   for v in (2, 3, 1) if v < len(counts)]
        handles.append(self.mpl.lines.Line2D([], [], color="black", lw=0.6, label="path"))
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  fontsize="small")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        sub = f", shown at {factor} × {factor} cells a pixel (most frequent)" if factor > 1 else ""
        ax.set_title(r.title(f"coverage ({nx} × {ny} cells of {c * 100:g} cm{sub})"))
        self.save(fig, "coverage.png",
                  f"Coverage cells: worked {(counts[2] + counts[3]) * c * c:.2f} m² (once "
                  f"{counts[2] * c * c:.2f} m²), overlapped {counts[3] * c * c:.2f} m², "
                  f"missed {counts[1] * c * c:.2f} m².")

    # -- feeding.png --

    def feeding(self):
        np, plt, r = self.np, self.plt, self.r
        f = r.feeding
        if f is None:
            self.skip("feeding.png", "no feeding.csv")
            return
        if len(f) == 0:
            self.skip("feeding.png", "feeding.csv has no portions")
            return
        portion = np.array(f.ints("portion"))
        rows = np.array(f.ints("row"))
        err = np.array(f.floats("error_m")) * 1000.0
        tol = np.array(f.floats("tolerance_m")) * 1000.0
        ok = np.array(f.flags("success"))
        fig, ax = plt.subplots(figsize=(max(8.0, min(0.25 * len(f) + 4, 20.0)), 5.5))
        order = np.argsort(portion, kind="stable")
        xs = portion[order]
        ax.fill_between(xs, -tol[order], tol[order], step="mid", color="tab:green",
                        alpha=0.15, lw=0, label="placement tolerance (±tolerance_m)")
        markers = "osD^v<>"
        landed = np.isfinite(err)
        lim = max(float(np.nanmax(np.abs(err))) if landed.any() else 0.0,
                  float(np.nanmax(tol)) if np.isfinite(tol).any() else 0.0, 1.0) * 1.25
        for j, row in enumerate(sorted(set(rows.tolist()))):
            m = markers[j % len(markers)]
            sel = rows == row
            for good, colour, what in ((True, "tab:green", "placed"), (False, "tab:red",
                                                                      "missed")):
                k = sel & landed & (ok == good)
                if k.any():
                    ax.scatter(portion[k], err[k], marker=m, s=36, color=colour,
                               edgecolors="black", linewidths=0.4, zorder=3,
                               label=f"row {row}: {what}")
            k = sel & ~landed
            if k.any():
                ax.scatter(portion[k], np.full(k.sum(), -lim * 0.95), marker="v", s=50,
                           color="tab:red", zorder=3, label=f"row {row}: nothing landed")
        ax.axhline(0.0, color="black", lw=0.6)
        ax.set_ylim(-lim, lim)
        ax.xaxis.set_major_locator(self.mpl.ticker.MaxNLocator(integer=True))
        ax.set_xlabel("portion")
        ax.set_ylabel("landing error [mm]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
        ax.set_title(r.title(f"feeding: {int(ok.sum())} of {len(f)} portions placed"))
        self.save(fig, "feeding.png",
                  f"Each portion's landing error against its placement tolerance: "
                  f"{int(ok.sum())} of {len(f)} placed, {int((~landed).sum())} with nothing landed.")

    # -- scene.png --

    def scene(self):
        path = self.r.path("scene.json")
        if not os.path.isfile(path):
            self.skip("scene.png", "no scene.json")
            return
        import contextlib
        import io
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            plot_scene(path, self.out, "scene.png", self.r.name)
        written = os.path.join(self.out, "scene.png")
        if os.path.isfile(written):
            self.written.append((written, "The vehicle and its arms among the cages, walls "
                                          "and poles at the first feeding stop."))
            if self.echo:
                print(written, flush=True)
        else:
            self.skip("scene.png", "scene.json has no robot shapes")


# --------------------------------------------------------------------------


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="plot_run.py",
        description="Plots a run directory written by `furrow run SCENARIO --out DIR`.")
    ap.add_argument("dir", metavar="DIR", help="the run directory")
    ap.add_argument("--out", metavar="PLOTDIR",
                    help="where the PNG files go (default DIR/plots)")
    return ap.parse_args(argv)


def make_out_dir(out):
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise StudyError(f"{out}: cannot create the plot directory: {e.strerror}") from None
    if not os.access(out, os.W_OK):
        raise StudyError(f"{out}: the plot directory is not writable")


def run(argv):
    args = parse_args(argv)
    r = Run(args.dir)
    out = args.out or os.path.join(args.dir, "plots")
    make_out_dir(out)
    Figures(r, out).all()
    return 0


def guarded(prog, body):
    """Runs body(); a StudyError is exit 2 with its message, anything else
    exit 3 (a defect) with the traceback."""
    try:
        return body()
    except StudyError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        return 130
    except SystemExit:
        raise
    except Exception:  # noqa: BLE001
        traceback.print_exc()
        print(f"{prog}: internal error (a defect in the plotting script; please report it "
              "with the directory)", file=sys.stderr)
        return EXIT_INTERNAL


def main(argv=None):
    return guarded("plot_run", lambda: run(sys.argv[1:] if argv is None else argv))


if __name__ == "__main__":
    sys.exit(main())
