#!/usr/bin/env python3
"""Plots a design-space exploration study written by `furrow study`.

Usage: scripts/plot_study.py DIR [--out PLOTDIR] [--metric NAME]...

`furrow plot DIR` runs this with the Python of the plotting venv
(scripts/setup_plot_env.sh). Reads DIR/summary.json, runs.csv,
candidates.csv, paths.csv, and route.csv and searches.csv where present,
and writes PNG figures into PLOTDIR (default DIR/plots):

  paths.png            every run's path over the route, coloured by the
                       run's cost (viable runs solid, others faint);
                       paths.csv is absent when the study stored no paths.
  viable_map.png       with >= 2 numeric design parameters: the candidates
                       over two of them (summary.json map_parameters, else
                       the first two numeric ones that are not searched),
                       viable or not, and the border: per x value the
                       largest viable y. Candidates that share (x, y) and
                       differ in other parameters make one point, viable
                       only if all of them are.
  boxplot_<M>.png      metric M per candidate over its test-set runs (by
                       default cost and xte_max_m). In a search study the
                       runs are those at the best value found per search.
                       summary.json plot_metrics, if present, replaces
                       the defaults.
  boxplot_best_<P>.png search studies: the best value of the searched
                       parameter P per candidate, over the test instances.

Prints each written file's path on stdout; notes on skipped figures go to
stderr. Exit code 2 on a missing or malformed study directory, an unknown
metric or missing matplotlib, with a message naming the file and what is
wrong.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

EXIT_USER_ERROR = 2
SEARCH_METHODS = ("golden_section", "nlopt")
DEFAULT_METRICS = ("cost", "xte_max_m")
DPI = 120
MAX_TICK_LABELS = 40

# Name suffix -> unit, for axis labels (longest suffixes first).
UNIT_SUFFIXES = (
    ("_radps", "rad/s"),
    ("_mps2", "m/s²"),
    ("_mps", "m/s"),
    ("_deg", "deg"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_mm", "mm"),
    ("_m", "m"),
    ("_s", "s"),
)


class StudyError(Exception):
    """A user error: missing or malformed input. Reported without traceback."""


# --------------------------------------------------------------------------
# Names, numbers and labels


def split_unit(name):
    """('xte_max_m') -> ('xte_max', 'm'); a name without a unit suffix -> (name, '')."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return name[: -len(suffix)], unit
    return name, ""


def axis_label(name):
    """A readable axis label with the unit from the name: 'xte max [m]'."""
    base, unit = split_unit(name)
    text = base.replace("_", " ")
    return f"{text} [{unit}]" if unit else text


def format_value(v):
    """A design value for a label: numbers compact, text as is."""
    if isinstance(v, float):
        if math.isnan(v):
            return "–"
        return f"{v:g}"
    return str(v)


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def is_finite(v):
    return isinstance(v, float) and math.isfinite(v)


def safe_file_part(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def shorten(text, n):
    return text if len(text) <= n else text[: n - 1] + "…"


# --------------------------------------------------------------------------
# Reading the study directory


class Table:
    """A CSV file: header, rows of strings and the line number of each row.

    A column name may appear twice (runs.csv: a design parameter that is
    also a metric, e.g. tag_spacing_m); by name, the first one is meant,
    `position` picks another.
    """

    def __init__(self, path, header, rows, lines):
        self.path = path
        self.header = header
        self.rows = rows
        self.lines = lines
        self.index = {}
        for i, name in enumerate(header):
            self.index.setdefault(name, i)

    def __len__(self):
        return len(self.rows)

    def has(self, column):
        return column in self.index

    def text(self, column):
        i = self.index[column]
        return [row[i] for row in self.rows]

    def floats(self, column, position=None):
        """Numbers; an empty cell is NaN. A non-number is a StudyError."""
        i = self.index[column] if position is None else position
        out = []
        for row, line in zip(self.rows, self.lines):
            cell = row[i].strip()
            if cell == "":
                out.append(math.nan)
                continue
            try:
                out.append(float(cell))
            except ValueError:
                raise StudyError(
                    f"{self.path}:{line}: column '{column}': "
                    f"'{shorten(cell, 40)}' is not a number") from None
        return out

    def ints(self, column, empty=None):
        """Integers; a non-integer cell is a StudyError, and so is an empty
        one unless `empty` gives its value."""
        i = self.index[column]
        out = []
        for row, line in zip(self.rows, self.lines):
            cell = row[i].strip()
            if cell == "" and empty is not None:
                out.append(empty)
                continue
            try:
                out.append(int(cell))
            except ValueError:
                try:
                    f = float(cell)
                except ValueError:
                    f = math.nan
                if not (math.isfinite(f) and f == int(f)):
                    raise StudyError(
                        f"{self.path}:{line}: column '{column}': "
                        f"'{shorten(cell, 40)}' is not an integer") from None
                out.append(int(f))
        return out

    def flags(self, column):
        """0/1 (or true/false) cells as booleans; empty is False."""
        i = self.index[column]
        out = []
        for row, line in zip(self.rows, self.lines):
            cell = row[i].strip().lower()
            if cell in ("1", "1.0", "true"):
                out.append(True)
            elif cell in ("", "0", "0.0", "false", "nan"):
                out.append(False)
            else:
                raise StudyError(
                    f"{self.path}:{line}: column '{column}': "
                    f"'{shorten(cell, 40)}' is not 0 or 1")
        return out


def save_figure(plt, fig, path):
    """Writes the figure as a PNG and closes it; StudyError naming the file
    if it cannot be written."""
    try:
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
    except OSError as e:
        raise StudyError(f"{path}: cannot write: {e.strerror or e}") from None
    finally:
        plt.close(fig)


def read_json(path, expect=dict):
    """The JSON document at path, which must be of type `expect` (an object
    by default); StudyError naming the file, line and column otherwise."""
    try:
        with open(path, encoding="utf-8") as f:
            value = json.load(f)
    except json.JSONDecodeError as e:
        raise StudyError(f"{path}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(f"{path}: cannot read: {e}") from None
    if not isinstance(value, expect):
        raise StudyError(f"{path}: expected a JSON {expect.__name__ if expect is not dict else 'object'}")
    return value


def read_csv(path, required=()):
    """Reads a comma-separated file with a header row (RFC 4180 quoting)."""
    if not os.path.isfile(path):
        raise StudyError(f"{path}: missing")
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            reader = csv.reader(f)
            try:
                header = [h.strip() for h in next(reader)]
            except StopIteration:
                raise StudyError(f"{path}: empty file (expected a header row)") from None
            seen = set(header)
            missing = [c for c in required if c not in seen]
            if missing:
                raise StudyError(
                    f"{path}: missing column(s) {', '.join(missing)} "
                    f"(header: {shorten(','.join(header), 200)})")
            rows, lines = [], []
            for row in reader:
                if not row or (len(row) == 1 and row[0].strip() == ""):
                    continue  # blank line
                if len(row) != len(header):
                    raise StudyError(
                        f"{path}:{reader.line_num}: {len(row)} fields, "
                        f"the header has {len(header)}")
                rows.append(row)
                lines.append(reader.line_num)
    except csv.Error as e:
        raise StudyError(f"{path}: malformed CSV: {e}") from None
    except UnicodeDecodeError as e:
        raise StudyError(f"{path}: not UTF-8 text ({e.reason})") from None
    except OSError as e:
        raise StudyError(f"{path}: cannot read: {e.strerror}") from None
    return Table(path, header, rows, lines)


class DesignParameter:
    def __init__(self, name, kind, numeric):
        self.name = name
        self.kind = kind
        self.numeric = numeric


class Study:
    """The study directory's contents, checked against the format."""

    def __init__(self, directory):
        self.dir = directory
        if not os.path.exists(directory):
            raise StudyError(f"{directory}: no such study directory")
        if not os.path.isdir(directory):
            raise StudyError(f"{directory}: not a directory")
        self._read_summary(os.path.join(directory, "summary.json"))
        names = [p.name for p in self.design]

        self.runs = read_csv(os.path.join(directory, "runs.csv"),
                             ("run_id", "candidate", "instance", "status", "cost", "viable"))
        self.candidates = read_csv(os.path.join(directory, "candidates.csv"),
                                   ["candidate", "viable"] + names)
        paths = os.path.join(directory, "paths.csv")  # absent: no paths stored
        self.paths = read_csv(paths, ("run_id", "x_m", "y_m")) if os.path.exists(paths) else None
        route = os.path.join(directory, "route.csv")
        self.route = read_csv(route, ("x_m", "y_m")) if os.path.exists(route) else None

        searches = os.path.join(directory, "searches.csv")
        self.searches = None
        if os.path.exists(searches):
            if self.search_parameter is not None:
                self.searches = read_csv(searches,
                                         ("candidate", "instance", self.search_parameter))
        elif self.method in SEARCH_METHODS:
            raise StudyError(f"{searches}: missing (the study's method is {self.method})")

        self._decode()

    def _read_summary(self, path):
        if not os.path.isfile(path):
            raise StudyError(f"{path}: missing (is {self.dir} a study directory "
                             "written by `furrow study`?)")
        s = read_json(path)

        def get(key, types, default=None, required=False):
            if key not in s or s[key] is None:
                if required:
                    raise StudyError(f"{path}: missing key '{key}'")
                return default
            if not isinstance(s[key], types):
                raise StudyError(f"{path}: '{key}' has the wrong type "
                                 f"({type(s[key]).__name__})")
            return s[key]

        self.name = str(get("study", (str, int, float), os.path.basename(
            os.path.normpath(self.dir))))
        self.method = get("method", str, "grid")
        self.design = []
        for i, p in enumerate(get("design_parameters", list, required=True)):
            if not isinstance(p, dict) or not isinstance(p.get("name"), str) or not p["name"]:
                raise StudyError(f"{path}: design_parameters[{i}] has no 'name'")
            kind = p.get("kind", "values")
            numeric = p.get("numeric")  # None: decided by candidates.csv
            self.design.append(DesignParameter(
                p["name"], kind, None if numeric is None else bool(numeric)))
        self.test_parameters = [str(t) for t in get("test_parameters", list, [])]
        self.metrics = [str(m) for m in get("metrics", list, [])]
        self.plot_metrics = [str(m) for m in get("plot_metrics", list, [])]
        criterion = get("criterion", dict, {})
        self.cost_description = criterion.get("cost") if isinstance(
            criterion.get("cost"), str) else ""
        self.best_candidate = get("best_candidate", int)
        self.search_parameter = get("search_parameter", str)
        self.map_parameters = get("map_parameters", list)
        if self.map_parameters is not None:
            if (len(self.map_parameters) != 2
                    or not all(isinstance(m, str) for m in self.map_parameters)):
                raise StudyError(f"{path}: map_parameters must be two parameter names")
            by_name = {p.name: p for p in self.design}
            for m in self.map_parameters:
                if m not in by_name:
                    raise StudyError(f"{path}: map_parameters: '{m}' is not a design parameter")
                if by_name[m].numeric is False:
                    raise StudyError(f"{path}: map_parameters: '{m}' is not numeric")
        self.summary_path = path

    def _decode(self):
        r = self.runs
        self.run_id = r.ints("run_id")
        self.run_candidate = r.ints("candidate")
        self.run_instance = r.ints("instance")
        self.run_evaluation = r.ints("evaluation") if r.has("evaluation") else [0] * len(r)
        self.run_status = [s.strip() for s in r.text("status")]
        self.run_cost = r.floats("cost")
        self.run_viable = r.flags("viable")

        c = self.candidates
        self.cand_index = c.ints("candidate")
        self.cand_viable = c.flags("viable")
        self.cand_design = {}  # parameter name -> values (float or str)
        for p in self.design:
            if p.numeric is None:
                cells = [v.strip() for v in c.text(p.name)]
                p.numeric = p.kind == "range" or all(_is_number(v) for v in cells if v)
            if p.numeric:
                self.cand_design[p.name] = c.floats(p.name)
            else:
                self.cand_design[p.name] = [v.strip() for v in c.text(p.name)]

    # -- derived --

    def run_ok(self, k):
        return self.run_status[k] == "ok"

    def candidate_row(self):
        """candidate index -> row number in candidates.csv."""
        return {c: i for i, c in enumerate(self.cand_index)}

    def candidate_label(self, row, exclude=()):
        parts = [format_value(self.cand_design[p.name][row])
                 for p in self.design if p.name not in exclude]
        return shorten(", ".join(parts), 40) if parts else f"#{self.cand_index[row]}"

    def label_parameters(self, exclude=()):
        return [p.name for p in self.design if p.name not in exclude]

    def map_axes(self):
        """The two numeric design parameters of the viable map, or None."""
        if self.map_parameters is not None:
            return tuple(self.map_parameters)
        numeric = [p.name for p in self.design
                   if p.numeric and p.name != self.search_parameter]
        return (numeric[0], numeric[1]) if len(numeric) >= 2 else None

    def metric_columns(self):
        """runs.csv columns that can be box-plotted."""
        h = self.runs.header
        cols = []
        if "message" in h and "wall_time_s" in h:
            cols = h[h.index("message") + 1: h.index("wall_time_s") + 1]
        for m in self.metrics + ["cost", "viable"]:
            if m in self.runs.index and m not in cols:
                cols.append(m)
        return cols

    def metric_values(self, metric):
        """A metric's runs.csv column: the one after 'message' when the name
        also names a design or test parameter's column."""
        h = self.runs.header
        position = None
        if "message" in h:
            start = h.index("message") + 1
            if metric in h[start:]:
                position = h.index(metric, start)
        return self.runs.floats(metric, position)


# --------------------------------------------------------------------------
# Viable map: points and border


def _key(v):
    """Merges values that differ by float noise only."""
    return float(f"{v:.12g}")


def aggregate_points(xs, ys, viable):
    """Merges candidates that share (x, y): {(x, y): (all_viable, count)}.

    Candidates with a NaN coordinate are left out. A point is viable only if
    every candidate at it is (the other design parameters differ).
    """
    points = {}
    for x, y, v in zip(xs, ys, viable):
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        k = (_key(x), _key(y))
        all_viable, n = points.get(k, (True, 0))
        points[k] = (all_viable and bool(v), n + 1)
    return points


def viable_border(xs, ys, viable, contiguous=False):
    """The border of the viable region: for each x value (ascending), the
    largest y whose point is viable, or None where no point at that x is.

    xs, ys, viable: one entry per candidate; points shared by several
    candidates are viable only if all are (see aggregate_points). With
    `contiguous`, the largest y such that it and every smaller y at that x
    are viable (None if the smallest is not), as the study's tables define
    the viable speed per CG shift.
    Returns a list of (x, y_max or None).
    """
    columns = {}
    for (x, y), (ok, _) in aggregate_points(xs, ys, viable).items():
        columns.setdefault(x, []).append((y, ok))
    border = []
    for x in sorted(columns):
        best = None
        for y, ok in sorted(columns[x]):
            if ok:
                best = y
            elif contiguous:
                break
        border.append((x, best))
    return border


def border_polyline(border):
    """A step line through the border: each x value's y_max held from the
    midpoint to the left neighbour to the midpoint to the right one (half a
    spacing past the ends). NaN breaks the line where an x has no viable y.
    Returns (xs, ys) lists; empty when no x has a viable point.
    """
    if not any(y is not None for _, y in border):
        return [], []
    x = [b[0] for b in border]
    n = len(x)
    if n == 1:
        half = 0.05 * abs(x[0]) if x[0] != 0 else 0.5
        edges = [x[0] - half, x[0] + half]
    else:
        mids = [(x[i] + x[i + 1]) / 2 for i in range(n - 1)]
        edges = [x[0] - (mids[0] - x[0])] + mids + [x[-1] + (x[-1] - mids[-1])]
    px, py = [], []
    previous = None
    for i, (_, y) in enumerate(border):
        if y is None:
            if previous is not None:
                px.append(math.nan)
                py.append(math.nan)
            previous = None
            continue
        px += [edges[i], edges[i + 1]]
        py += [y, y]
        previous = y
    return px, py


# --------------------------------------------------------------------------
# Figures


def import_plotting():
    """numpy and matplotlib (Agg), or a StudyError telling how to get them."""
    try:
        import numpy
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot
    except ImportError as e:
        raise StudyError(
            f"{e.name or 'matplotlib'} is not installed for {sys.executable}: run "
            "scripts/setup_plot_env.sh and use the venv's python "
            "(or `furrow plot`)") from None
    return numpy, matplotlib, matplotlib.pyplot


class Plotter:
    def __init__(self, study, out_dir):
        self.s = study
        self.out = out_dir
        self.np, self.mpl, self.plt = import_plotting()
        self.written = []

    def save(self, fig, name):
        path = os.path.join(self.out, name)
        save_figure(self.plt, fig, path)
        self.written.append(path)
        print(path, flush=True)

    def title(self, what):
        return f"{self.s.name}: {what}"

    # -- paths.png --

    def paths(self):
        np, plt, s = self.np, self.plt, self.s
        from matplotlib.collections import LineCollection
        from matplotlib.lines import Line2D

        has_route = s.route is not None and len(s.route) >= 2
        if s.paths is None and not has_route:
            print("plot_study: paths.png skipped: no paths.csv and no route.csv",
                  file=sys.stderr)
            return
        run_ids = s.paths.ints("run_id") if s.paths is not None else []
        xs = np.array(s.paths.floats("x_m") if s.paths is not None else [])
        ys = np.array(s.paths.floats("y_m") if s.paths is not None else [])
        by_run = {rid: k for k, rid in enumerate(s.run_id)}

        # Group rows by run id (stable: keeps each run's point order).
        segments = {"viable": [], "other": [], "failed": []}
        costs = {"viable": [], "other": []}
        if run_ids:
            ids = np.array(run_ids)
            order = np.argsort(ids, kind="stable")
            ids_sorted = ids[order]
            starts = np.flatnonzero(np.r_[True, ids_sorted[1:] != ids_sorted[:-1]])
            ends = np.r_[starts[1:], len(ids_sorted)]
            for a, b in zip(starts, ends):
                rows = order[a:b]
                pts = np.column_stack([xs[rows], ys[rows]])
                pts = pts[np.isfinite(pts).all(axis=1)]
                if len(pts) < 2:
                    continue
                k = by_run.get(int(ids_sorted[a]))
                cost = s.run_cost[k] if k is not None else math.nan
                if k is None or not s.run_ok(k) or not math.isfinite(cost):
                    segments["failed"].append(pts)
                elif s.run_viable[k]:
                    segments["viable"].append(pts)
                    costs["viable"].append(cost)
                else:
                    segments["other"].append(pts)
                    costs["other"].append(cost)

        fig, ax = plt.subplots(figsize=(9, 7))
        all_costs = costs["viable"] + costs["other"]
        cmap = plt.get_cmap("viridis")
        norm = None
        if all_costs:
            lo, hi = min(all_costs), max(all_costs)
            if lo == hi:
                lo, hi = lo - 0.5, hi + 0.5
            norm = self.mpl.colors.Normalize(lo, hi)
        n_paths = sum(len(v) for v in segments.values())
        many = n_paths > 200
        handles = []
        if segments["failed"]:
            lc = LineCollection(segments["failed"], colors="0.6", linewidths=0.5,
                                alpha=0.4, linestyles="dotted", zorder=1)
            ax.add_collection(lc)
            handles.append(Line2D([], [], color="0.6", lw=0.8, ls=":",
                                  label=f"failed run ({len(segments['failed'])})"))
        if segments["other"]:
            lc = LineCollection(segments["other"], cmap=cmap, norm=norm,
                                linewidths=0.5, alpha=0.25 if many else 0.4, zorder=2)
            lc.set_array(np.array(costs["other"]))
            ax.add_collection(lc)
            handles.append(Line2D([], [], color=cmap(0.5), lw=0.6, alpha=0.4,
                                  label=f"non-viable run ({len(segments['other'])})"))
        if segments["viable"]:
            lc = LineCollection(segments["viable"], cmap=cmap, norm=norm,
                                linewidths=0.8 if many else 1.4,
                                alpha=0.7 if many else 0.9, zorder=3)
            lc.set_array(np.array(costs["viable"]))
            ax.add_collection(lc)
            handles.append(Line2D([], [], color=cmap(0.5), lw=1.4,
                                  label=f"viable run ({len(segments['viable'])})"))
        if has_route:
            rx, ry = s.route.floats("x_m"), s.route.floats("y_m")
            ax.plot(rx, ry, color="black", ls="--", lw=1.2, zorder=4)
            handles.insert(0, Line2D([], [], color="black", ls="--", lw=1.2, label="route"))
        if norm is not None:
            sm = self.mpl.cm.ScalarMappable(norm=norm, cmap=cmap)
            sm.set_array([])
            cbar = fig.colorbar(sm, ax=ax, shrink=0.85)
            what = "run cost (lower is better)"
            if s.cost_description:
                what += "\n" + shorten(s.cost_description, 60)
            cbar.set_label(what)
        if n_paths == 0:
            ax.text(0.5, 0.5, "no paths recorded", transform=ax.transAxes,
                    ha="center", va="center", color="0.4")
        ax.autoscale_view()
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(axis_label("x_m"))
        ax.set_ylabel(axis_label("y_m"))
        ax.set_title(self.title(f"paths of {n_paths} runs"))
        ax.grid(True, alpha=0.3)
        if handles:
            ax.legend(handles=handles, loc="best", fontsize="small")
        self.save(fig, "paths.png")

    # -- viable_map.png --

    def viable_map(self):
        plt, s = self.plt, self.s
        axes = s.map_axes()
        if axes is None:
            n = sum(1 for p in s.design if p.numeric and p.name != s.search_parameter)
            print(f"plot_study: viable_map.png skipped: needs 2 numeric design "
                  f"parameters, the study has {n}", file=sys.stderr)
            return
        xn, yn = axes
        cx, cy = s.cand_design[xn], s.cand_design[yn]
        points = aggregate_points(cx, cy, s.cand_viable)
        if not points:
            # e.g. a per-instance search's parameter: no value per candidate.
            print(f"plot_study: viable_map.png skipped: no candidate has values of "
                  f"both {xn} and {yn}", file=sys.stderr)
            return
        shared = any(n > 1 for _, n in points.values())

        fig, ax = plt.subplots(figsize=(8, 6.5))
        ok = [(x, y) for (x, y), (v, _) in points.items() if v]
        bad = [(x, y) for (x, y), (v, _) in points.items() if not v]
        if ok:
            ax.scatter(*zip(*ok), marker="o", s=60, color="tab:green",
                       edgecolors="darkgreen", zorder=3, label=f"viable ({len(ok)})")
        if bad:
            ax.scatter(*zip(*bad), marker="x", s=60, color="tab:red", linewidths=2,
                       zorder=3, label=f"not viable ({len(bad)})")
        # The border the study's tables write: the largest y at which it
        # and every smaller y at that x are viable.
        px, py = border_polyline(viable_border(cx, cy, s.cand_viable, contiguous=True))
        if px:
            ax.plot(px, py, color="tab:green", lw=2, zorder=2,
                    label="border (largest y viable with every smaller y)")
        elif points:
            ax.plot([], [], " ", label="no viable point: no border")
        rows = s.candidate_row()
        if s.best_candidate is not None and s.best_candidate in rows:
            r = rows[s.best_candidate]
            if is_finite(cx[r]) and is_finite(cy[r]):
                ax.scatter([cx[r]], [cy[r]], marker="*", s=260, facecolors="gold",
                           edgecolors="black", zorder=4, label="best candidate")
        ax.set_xlabel(axis_label(xn))
        ax.set_ylabel(axis_label(yn))
        ax.set_title(self.title(f"viable designs ({sum(s.cand_viable)} of "
                                f"{len(s.cand_index)} candidates)"))
        ax.grid(True, alpha=0.3)
        legend_title = None
        if shared:
            legend_title = ("points merge candidates that differ\n"
                            "in other parameters: viable = all viable")
        ax.legend(loc="best", fontsize="small", title=legend_title,
                  title_fontsize="small")
        ax.margins(0.08)
        self.save(fig, "viable_map.png")

    # -- box plots --

    def _boxplot(self, groups, ylabel, title, xlabel, name):
        """groups: list of (tick label, values, viable or None, note)."""
        np, plt = self.np, self.plt
        n = len(groups)
        width = max(7.0, min(2.0 + 0.45 * n, 20.0))
        fig, ax = plt.subplots(figsize=(width, 6))
        positions = list(range(1, n + 1))
        data = [(p, g) for p, g in zip(positions, groups) if g[1]]
        if data:
            bp = ax.boxplot([g[1] for _, g in data], positions=[p for p, _ in data],
                            whis=(0, 100), widths=0.6, patch_artist=True,
                            showfliers=False,
                            medianprops=dict(color="black", lw=2))
            for patch, (_, g) in zip(bp["boxes"], data):
                viable = g[2]
                patch.set_facecolor({True: "#9fd89f", False: "#f2a7a7",
                                     None: "#a7c7e7"}[viable])
                patch.set_edgecolor("0.25")
            total = sum(len(g[1]) for _, g in data)
            if total <= 5000:  # the runs themselves, jittered sideways
                rng = np.random.default_rng(0)
                px = np.concatenate([np.full(len(g[1]), float(p)) for p, g in data])
                py = np.concatenate([np.asarray(g[1], dtype=float) for _, g in data])
                ax.scatter(px + rng.uniform(-0.12, 0.12, len(px)), py, s=8,
                           color="0.15", alpha=0.5, zorder=3, linewidths=0)
        for p, g in zip(positions, groups):
            if not g[1] or g[3]:
                text = g[3] if g[3] else "no data"
                ax.annotate(text, (p, 1.0), xycoords=("data", "axes fraction"),
                            xytext=(0, -4), textcoords="offset points",
                            ha="center", va="top", fontsize="x-small", color="0.35",
                            rotation=90 if n > 8 else 0)
        ax.set_xlim(0.4, n + 0.6)
        labels = [g[0] for g in groups]
        if n > MAX_TICK_LABELS:
            step = math.ceil(n / MAX_TICK_LABELS)
            shown = positions[::step]
            ax.set_xticks(shown)
            ax.set_xticklabels([labels[p - 1] for p in shown], rotation=90, fontsize="x-small")
        else:
            ax.set_xticks(positions)
            long = n > 6 or max((len(t) for t in labels), default=0) > 14
            ax.set_xticklabels(labels, rotation=45 if long else 0,
                               ha="right" if long else "center",
                               fontsize="small" if n > 12 else "medium")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, axis="y", alpha=0.3)
        if any(g[2] is not None for g in groups):
            from matplotlib.patches import Patch
            ax.legend(handles=[Patch(facecolor="#9fd89f", edgecolor="0.25",
                                     label="viable candidate"),
                               Patch(facecolor="#f2a7a7", edgecolor="0.25",
                                     label="non-viable candidate")],
                      loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
        self.save(fig, name)

    def _candidate_xlabel(self, exclude):
        names = self.s.label_parameters(exclude)
        if not names:
            return "candidate"
        return "candidate (" + ", ".join(axis_label(n) for n in names) + ")"

    def _best_runs(self):
        """Search studies: per candidate, the runs at the best value of each
        search (the evaluation whose searched value is nearest the best)."""
        s = self.s
        p = s.search_parameter
        if s.searches is None or not s.runs.has(p):
            return None
        values = s.runs.floats(p)
        by_cand = {}
        for k, c in enumerate(s.run_candidate):
            by_cand.setdefault(c, []).append(k)
        chosen = {}
        sc = s.searches.ints("candidate")
        si = s.searches.ints("instance", empty=-1)  # empty: per-candidate search
        sb = s.searches.floats(p)
        for c, inst, best in zip(sc, si, sb):
            ks = [k for k in by_cand.get(c, []) if inst < 0 or s.run_instance[k] == inst]
            ks = [k for k in ks if math.isfinite(values[k])]
            if not ks or not math.isfinite(best):
                continue
            nearest = min(abs(values[k] - best) for k in ks)
            evals = {s.run_evaluation[k] for k in ks if abs(values[k] - best) == nearest}
            e = min(evals)
            chosen.setdefault(c, []).extend(
                k for k in ks if s.run_evaluation[k] == e and abs(values[k] - best) == nearest)
        return chosen

    def metric_boxplot(self, metric):
        s = self.s
        vals = s.metric_values(metric)
        exclude = ()
        runs_of = None
        note = "over the test set"
        if s.searches is not None:
            runs_of = self._best_runs()
            if runs_of is not None:
                exclude = (s.search_parameter,)
                note = f"runs at the best {split_unit(s.search_parameter)[0].replace('_', ' ')} found"
        if runs_of is None:
            runs_of = {}
            for k, c in enumerate(s.run_candidate):
                runs_of.setdefault(c, []).append(k)
        rows = s.candidate_row()
        cands = sorted(set(rows) | set(runs_of))
        groups = []
        for c in cands:
            ks = runs_of.get(c, [])
            data = [vals[k] for k in ks if s.run_ok(k) and math.isfinite(vals[k])]
            failed = sum(1 for k in ks if not s.run_ok(k))
            if c in rows:
                label = s.candidate_label(rows[c], exclude)
                viable = s.cand_viable[rows[c]]
            else:
                label, viable = f"#{c}", None
            extra = f"{failed} failed" if failed else ""
            if not data:
                extra = "all failed" if failed else "no data"
            groups.append((label, data, viable, extra))
        self._boxplot(groups, axis_label(metric),
                      self.title(f"{axis_label(metric)} per candidate ({note})"),
                      self._candidate_xlabel(exclude),
                      f"boxplot_{safe_file_part(metric)}.png")

    def best_boxplot(self):
        s = self.s
        p = s.search_parameter
        t = s.searches
        sc = t.ints("candidate")
        sb = t.floats(p)
        conv = t.flags("converged") if t.has("converged") else [True] * len(t)
        # Only searches whose best point is viable give a "largest viable"
        # value; the others are counted under the box.
        good = t.flags("viable") if t.has("viable") else [True] * len(t)
        rows = s.candidate_row()
        per = {}
        for c, b, ok, v in zip(sc, sb, conv, good):
            per.setdefault(c, []).append((b, ok, v))
        groups = []
        for c in sorted(per):
            data = [b for b, _, v in per[c] if v and math.isfinite(b)]
            not_conv = sum(1 for _, ok, _ in per[c] if not ok)
            not_viable = sum(1 for _, _, v in per[c] if not v)
            label = s.candidate_label(rows[c], (p,)) if c in rows else f"#{c}"
            viable = s.cand_viable[rows[c]] if c in rows else None
            notes = []
            if not_viable:
                notes.append(f"{not_viable} of {len(per[c])} not viable")
            if not_conv:
                notes.append(f"{not_conv} not converged")
            extra = ", ".join(notes)
            if not data:
                extra = "no viable value"
            groups.append((label, data, viable, extra))
        if not groups:
            groups = [("(no searches)", [], None, "")]
        self._boxplot(groups, "best " + axis_label(p),
                      self.title(f"best {axis_label(p)} per candidate over the test instances"),
                      self._candidate_xlabel((p,)),
                      f"boxplot_best_{safe_file_part(p)}.png")


# --------------------------------------------------------------------------


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="plot_study.py",
        description="Plots a design-space study directory written by `furrow study`.")
    ap.add_argument("dir", metavar="DIR", help="the study directory")
    ap.add_argument("--out", metavar="PLOTDIR",
                    help="where the PNG files go (default DIR/plots)")
    ap.add_argument("--metric", metavar="NAME", action="append",
                    help="a runs.csv metric to box-plot per candidate (repeatable; "
                         "default: cost and xte_max_m when present)")
    return ap.parse_args(argv)


def run(argv):
    args = parse_args(argv)
    study = Study(args.dir)
    available = study.metric_columns()
    if args.metric:
        metrics = list(dict.fromkeys(args.metric))
        for m in metrics:
            if m not in study.runs.index or m in ("run_id", "candidate", "instance",
                                                   "evaluation", "status", "message"):
                raise StudyError(
                    f"{study.runs.path}: no metric '{m}' (metrics: {', '.join(available)})")
            study.metric_values(m)  # a text column is an error here, not later
    else:
        metrics = default_metrics(study)

    out = args.out or os.path.join(args.dir, "plots")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise StudyError(f"{out}: cannot create the plot directory: {e.strerror}") from None
    if not os.access(out, os.W_OK):
        raise StudyError(f"{out}: the plot directory is not writable")

    draw_figures(study, out, metrics)
    return 0


def default_metrics(study):
    """The study file's plot metrics, else the defaults that are there."""
    wanted = study.plot_metrics or DEFAULT_METRICS
    return [m for m in wanted if m in study.runs.index]


def draw_figures(study, out, metrics):
    """Every figure of the study into `out`; returns the Plotter (its
    `written` lists the files)."""
    plotter = Plotter(study, out)
    scenes = os.path.join(study.dir, "scenes")
    if os.path.isdir(scenes):
        labels = {}
        for k in range(len(study.candidates)):
            try:
                labels[str(study.candidates.ints("candidate")[k])] = study.candidate_label(k)
            except Exception:  # a label is a nicety: the file name remains
                pass
        for f in sorted(os.listdir(scenes)):
            if f.startswith("candidate_") and f.endswith(".json"):
                cid = f[len("candidate_"):-len(".json")]
                plot_scene(os.path.join(scenes, f), out, f"arm_views_{cid}.png",
                           f"{study.name}: {labels.get(cid, 'candidate ' + cid)}")
                if os.path.isfile(os.path.join(out, f"arm_views_{cid}.png")):
                    plotter.written.append(os.path.join(out, f"arm_views_{cid}.png"))
    plotter.paths()
    plotter.viable_map()
    for m in metrics:
        plotter.metric_boxplot(m)
    if study.searches is not None:
        plotter.best_boxplot()
    elif study.method in SEARCH_METHODS or os.path.exists(
            os.path.join(study.dir, "searches.csv")):
        print("plot_study: boxplot_best skipped: summary.json names no search_parameter",
              file=sys.stderr)
    return plotter


def read_scene(path):
    try:
        with open(path, encoding="utf-8") as f:
            scene = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise StudyError(f"{path}: cannot read the scene: {e}") from None
    for key in ("robot", "objects"):
        if not isinstance(scene.get(key), list):
            raise StudyError(f"{path}: '{key}' is missing or not a list")
    return scene


def shape_corners(np, shape):
    """The 8 corners of a box, or of a cylinder's bounding prism with a
    16-gon section, in the world frame."""
    sx, sy, sz = shape["size"]
    if shape["kind"] == "box":
        local = np.array([[x, y, z] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2)
                          for z in (-sz / 2, sz / 2)])
    else:
        a = np.linspace(0, 2 * np.pi, 16, endpoint=False)
        ring = np.stack([sx * np.cos(a), sx * np.sin(a)], axis=1)
        local = np.array([[p[0], p[1], z] for z in (-sz / 2, sz / 2) for p in ring])
    rot = np.array(shape["rotation"])
    return local @ rot.T + np.array(shape["position"])


def plot_scene(path, out_dir, name, title):
    """A top view (x-y) and a side view across the lane (y-z) of a scene:
    the vehicle's body and arm links at its first feeding stop, and the
    cages, walls and door poles near it, each shape as the convex hull of
    its corners in the view's plane; the least clearance in the title."""
    np, _, plt = import_plotting()
    scene = read_scene(path)
    robot = scene["robot"]
    if not robot:
        return
    pts = np.concatenate([shape_corners(np, s) for s in robot])
    lo, hi = pts.min(axis=0) - 1.0, pts.max(axis=0) + 1.0
    near = [o for o in scene["objects"]
            if np.all(shape_corners(np, o).max(axis=0)[:2] >= lo[:2])
            and np.all(shape_corners(np, o).min(axis=0)[:2] <= hi[:2])]
    fig, (top, side) = plt.subplots(1, 2, figsize=(12, 5))

    def hull(ax, corners, i, j, **kw):
        p = corners[:, [i, j]]
        # Convex hull by angle about the centroid (a box's or prism's
        # projection is convex).
        c = p.mean(axis=0)
        order = np.argsort(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]))
        ax.fill(p[order, 0], p[order, 1], **kw)

    for o in near:
        kind = o["name"].split(" ")[0]
        colour = {"cage": "#c8b68a", "wall": "#8c8c8c", "pole": "#444444"}.get(kind, "#999999")
        for ax, (i, j) in ((top, (0, 1)), (side, (1, 2))):
            hull(ax, shape_corners(np, o), i, j, color=colour, alpha=0.5, lw=0)
    for s in robot:
        arm = s["name"].startswith(("arm_", "outlet"))
        colour = "#d62728" if arm else "#1f77b4"
        for ax, (i, j) in ((top, (0, 1)), (side, (1, 2))):
            hull(ax, shape_corners(np, s), i, j, facecolor=colour, alpha=0.7 if arm else 0.35,
                 edgecolor="black", lw=0.5)
    top.set_xlim(lo[0], hi[0])
    top.set_ylim(lo[1], hi[1])
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("top view")
    side.set_xlim(lo[1], hi[1])
    side.set_ylim(0.0, max(hi[2], 1.5))
    side.set_xlabel("y [m] (across the lane)")
    side.set_ylabel("z [m]")
    side.set_title("side view (looking along the row)")
    for ax in (top, side):
        ax.set_aspect("equal")
        ax.grid(True, lw=0.3)
    clr = scene.get("clearance_m")
    t = scene.get("t_s")
    fig.suptitle(f"{title} at its first feeding stop (t = {t:.2f} s); least clearance "
                 f"{clr * 1000:.0f} mm" if isinstance(clr, (int, float)) and isinstance(t, (int, float))
                 else title)
    out = os.path.join(out_dir, name)
    try:
        fig.savefig(out, dpi=DPI, bbox_inches="tight")
    except OSError as e:
        raise StudyError(f"{out}: cannot write: {e.strerror or e}") from None
    finally:
        plt.close(fig)
    print(out, flush=True)


def main(argv=None):
    try:
        return run(sys.argv[1:] if argv is None else argv)
    except StudyError as e:
        print(f"plot_study: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
