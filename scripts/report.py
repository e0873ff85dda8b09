#!/usr/bin/env python3
"""Writes one self-contained HTML report of a run or a study directory.

Usage: scripts/report.py DIR [--out FILE] [--quiet]

`furrow report DIR` runs this with the Python of the plotting venv. DIR is
a run directory (`furrow run SCENARIO --out DIR`: trace.csv) or a study
directory (`furrow study STUDY --out DIR`: summary.json, runs.csv). The
report (default DIR/report.html) holds:

  run    the figures of plot_run.py, the figures not drawn and why,
         summary.json as tables (nested objects as sub-tables, lists of
         objects as tables), and columns.json's units and meanings;
  study  the candidates (candidates.csv, columns empty in every row left
         out), the figures of plot_study.py, and summary.json as tables.

The figures are PNG data URIs: the file needs no other file, no network
and no JavaScript. Prints the report's path on stdout. Exit code 2 on a
missing or malformed directory (naming the file and what is wrong), 3 on
an internal error.
"""
import argparse
import base64
import contextlib
import html
import io
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plot_run  # noqa: E402
import plot_study  # noqa: E402
from plot_study import StudyError  # noqa: E402

MAX_LIST_ITEMS = 60      # a list of numbers longer than this is cut, with its length
MAX_TABLE_ROWS = 2000    # rows of candidates.csv shown

STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 2em auto;
       max-width: 1200px; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.8em; }
p.meta { color: #555; margin-top: 0; }
p.status-bad { background: #fde2e2; border: 1px solid #d62728; padding: 0.5em; }
nav a { margin-right: 1em; }
figure { margin: 1.2em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { color: #444; font-size: 0.95em; margin-top: 0.3em; }
table { border-collapse: collapse; margin: 0.2em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
table.kv > tbody > tr > th { white-space: nowrap; }
div.scroll { overflow-x: auto; max-width: 100%; }
ul.skipped { color: #555; }
"""


# --------------------------------------------------------------------------
# HTML pieces


def esc(text):
    return html.escape(str(text), quote=True)


def format_scalar(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "NaN"
        return f"{v:.6g}"
    return str(v)


def scalar_cell(v):
    cls = ' class="num"' if isinstance(v, (int, float)) and not isinstance(v, bool) else ""
    return f"<td{cls}>{esc(format_scalar(v))}</td>"


def is_scalar(v):
    return v is None or isinstance(v, (str, int, float, bool))


def json_value(v, anchor):
    """The HTML of one JSON value: scalars as text, objects as key-value
    tables, lists of scalars inline, lists of objects as tables."""
    if is_scalar(v):
        return esc(format_scalar(v))
    if isinstance(v, dict):
        return json_table(v, anchor)
    if not v:
        return "<em>(none)</em>"
    if all(is_scalar(x) for x in v):
        shown = ", ".join(format_scalar(x) for x in v[:MAX_LIST_ITEMS])
        more = f" … ({len(v)} values)" if len(v) > MAX_LIST_ITEMS else ""
        return esc(f"[{shown}{more}]")
    if all(isinstance(x, dict) for x in v):
        keys = []
        for x in v:
            for k in x:
                if k not in keys:
                    keys.append(k)
        ident = f' id="{esc(anchor)}"' if anchor else ""
        out = [f"<div class=\"scroll\"><table{ident}><thead><tr>"]
        out += [f"<th>{esc(k)}</th>" for k in keys]
        out.append("</tr></thead><tbody>")
        for x in v:
            out.append("<tr>")
            for k in keys:
                val = x.get(k, "")
                out.append(scalar_cell(val) if is_scalar(val)
                           else f"<td>{json_value(val, None)}</td>")
            out.append("</tr>")
        out.append("</tbody></table></div>")
        return "".join(out)
    return "<ol>" + "".join(f"<li>{json_value(x, None)}</li>" for x in v) + "</ol>"


def json_table(obj, anchor=None):
    ident = f' id="{esc(anchor)}"' if anchor else ""
    rows = []
    for k, v in obj.items():
        sub = f"{anchor}-{k}" if anchor else None
        cell = scalar_cell(v) if is_scalar(v) else f"<td>{json_value(v, sub)}</td>"
        rows.append(f"<tr><th>{esc(k)}</th>{cell}</tr>")
    return f'<table class="kv"{ident}><tbody>{"".join(rows)}</tbody></table>'


def figure_html(path, caption):
    name = os.path.splitext(os.path.basename(path))[0]
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return (f'<figure id="fig-{esc(name)}"><img alt="{esc(name)}: {esc(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption><b>{esc(name)}</b>: '
            f"{esc(caption)}</figcaption></figure>")


def csv_table(table, ident, max_rows=MAX_TABLE_ROWS):
    """A CSV Table as HTML, without the columns empty in every row."""
    keep = [i for i, _ in enumerate(table.header)
            if any(row[i].strip() for row in table.rows)]
    out = [f'<div class="scroll"><table id="{esc(ident)}"><thead><tr>']
    out += [f"<th>{esc(table.header[i])}</th>" for i in keep]
    out.append("</tr></thead><tbody>")
    for row in table.rows[:max_rows]:
        out.append("<tr>")
        for i in keep:
            cell = row[i].strip()
            num = plot_study._is_number(cell)
            # Numbers with a fraction or exponent to 6 significant digits.
            text = f"{float(cell):.6g}" if num and any(ch in cell for ch in ".eE") else cell
            out.append(f'<td{" class=num" if num else ""}>{esc(text)}</td>')
        out.append("</tr>")
    out.append("</tbody></table></div>")
    dropped = len(table.header) - len(keep)
    notes = []
    if len(table.rows) > max_rows:
        notes.append(f"the first {max_rows} of {len(table.rows)} rows")
    if dropped:
        notes.append(f"{dropped} columns empty in every row left out")
    note = f"<p class=\"meta\">{esc('; '.join(notes))}.</p>" if notes else ""
    return "".join(out) + note


def page(title, meta, sections):
    """sections: [(id, heading, html)]."""
    nav = " ".join(f'<a href="#{esc(i)}">{esc(h)}</a>' for i, h, _ in sections)
    body = "".join(f'<h2 id="{esc(i)}">{esc(h)}</h2>\n{content}\n' for i, h, content in sections)
    # Which copy of the scripts made the page (the source tree's, or an
    # installed share/furrow/scripts).
    generator = "furrow report (" + os.path.abspath(__file__) + ")"
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<meta name=\"generator\" content=\"{esc(generator)}\">\n"
            f"<title>{esc(title)}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
            f"<h1>{esc(title)}</h1>\n{meta}\n<nav>{nav}</nav>\n{body}</body>\n</html>\n")


def figures_section(written, skipped):
    parts = [figure_html(p, c) for p, c in written]
    if not parts:
        parts.append("<p>No figure: the directory has none of the data they need.</p>")
    if skipped:
        items = "".join(f"<li>{esc(n)}: {esc(why)}</li>" for n, why in skipped)
        parts.append(f"<p>Not drawn:</p><ul class=\"skipped\">{items}</ul>")
    return "\n".join(parts)


# --------------------------------------------------------------------------
# Run and study reports


def run_report(directory, tmp):
    run = plot_run.Run(directory)
    figs = plot_run.Figures(run, tmp, echo=False)
    figs.all()
    s = run.summary
    title = f"Run {run.name}"
    facts = []
    for key, what in (("status", "status"), ("end_reason", "end"), ("vehicle", "vehicle"),
                      ("model", "model"), ("controller", "controller"),
                      ("sim_time_s", "simulated s")):
        if key in s and is_scalar(s[key]):
            facts.append(f"{what} {format_scalar(s[key])}")
    meta = f'<p class="meta">{esc(os.path.abspath(directory))}'
    meta += (" — " + esc(", ".join(facts)) if facts else "") + "</p>"
    if s.get("status") not in (None, "ok"):
        meta += f'<p class="status-bad">{esc(s.get("status"))}: {esc(s.get("message", ""))}</p>'
    sections = [("figures", "Figures", figures_section(figs.written, figs.skipped))]
    if s:
        sections.append(("summary", "Summary", json_table(s, "summary")))
    else:
        sections.append(("summary", "Summary", "<p>No summary.json.</p>"))
    if run.columns_json:
        rows = []
        for file, cols in run.columns_json.items():
            if not isinstance(cols, dict):
                continue
            for name, spec in cols.items():
                spec = spec if isinstance(spec, dict) else {}
                rows.append(f"<tr><td>{esc(file)}</td><td>{esc(name)}</td>"
                            f"<td>{esc(spec.get('unit', ''))}</td>"
                            f"<td>{esc(spec.get('meaning', ''))}</td></tr>")
        sections.append(("columns", "Columns",
                         "<table id=\"columns-table\"><thead><tr><th>file</th><th>column</th>"
                         "<th>unit</th><th>meaning</th></tr></thead><tbody>"
                         + "".join(rows) + "</tbody></table>"))
    return page(title, meta, sections)


def study_report(directory, tmp):
    study = plot_study.Study(directory)
    # Plotter notes go to stderr as with `furrow plot`; the paths it
    # prints are of the temporary directory.
    with contextlib.redirect_stdout(io.StringIO()):
        plotter = plot_study.draw_figures(study, tmp, plot_study.default_metrics(study))
    title = f"Study {study.name}"
    summary = plot_run.read_json(study.summary_path)
    facts = [f"method {study.method}", f"{len(study.cand_index)} candidates",
             f"{sum(study.cand_viable)} viable", f"{len(study.run_id)} runs"]
    if study.best_candidate is not None:
        facts.append(f"best candidate {study.best_candidate}")
    meta = (f'<p class="meta">{esc(os.path.abspath(directory))} — {esc(", ".join(facts))}'
            "</p>")
    captions = {
        "paths": "Every run's path over the route, coloured by the run's cost.",
        "viable_map": "Viable and non-viable candidates over two design parameters, "
                      "with the border.",
    }
    written = []
    for p in plotter.written:
        name = os.path.splitext(os.path.basename(p))[0]
        caption = captions.get(name)
        if caption is None and name.startswith("boxplot_best_"):
            caption = f"The best {name[len('boxplot_best_'):]} per candidate over the test set."
        elif caption is None and name.startswith("boxplot_"):
            caption = f"{name[len('boxplot_'):]} per candidate over its runs."
        elif caption is None:
            caption = "A candidate at its first feeding stop."
        written.append((p, caption))
    sections = [
        ("candidates", "Candidates", csv_table(study.candidates, "candidates")),
        ("figures", "Figures", figures_section(written, [])),
        ("summary", "Summary", json_table(summary, "summary")),
    ]
    return page(title, meta, sections)


def write_atomically(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        tmp = f"{path}.tmp{os.getpid()}"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as e:
        raise StudyError(f"{path}: cannot write the report: {e.strerror or e}") from None


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="report.py",
        description="Writes one self-contained HTML report of a run or a study directory.")
    ap.add_argument("dir", metavar="DIR", help="a run or a study directory")
    ap.add_argument("--out", metavar="FILE", help="the report (default DIR/report.html)")
    ap.add_argument("--quiet", action="store_true",
                    help="print nothing on success (no path, no notes on figures left out)")
    return ap.parse_args(argv)


def run(argv):
    args = parse_args(argv)
    plot_run.QUIET = args.quiet
    kind = plot_run.classify_directory(args.dir)
    out = args.out or os.path.join(args.dir, "report.html")
    with tempfile.TemporaryDirectory(prefix="furrow_report_") as tmp:
        if kind == "run":
            text = run_report(args.dir, tmp)
        else:
            with contextlib.redirect_stderr(io.StringIO()) if args.quiet \
                    else contextlib.nullcontext():
                text = study_report(args.dir, tmp)
    write_atomically(out, text)
    if not args.quiet:
        print(out, flush=True)
    return 0


def main(argv=None):
    return plot_run.guarded("report", lambda: run(sys.argv[1:] if argv is None else argv))


if __name__ == "__main__":
    sys.exit(main())
