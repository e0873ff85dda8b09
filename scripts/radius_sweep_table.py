#!/usr/bin/env python3
"""The table of docs/wheel_radius.md ("The drain sweep") from the runs.csv of
config/studies/mink_radius_load_sweep.yaml:

    furrow study config/studies/mink_radius_load_sweep.yaml --out out/radius_sweep
    python3 scripts/radius_sweep_table.py out/radius_sweep/runs.csv

Per estimator, side count and drain per side: the largest RMS error after
three tags and the smallest 2-sigma coverage over the tag spacings and
reader spacings (the worst cell and where it is), and the cells meeting
the targets (RMS < 1 mm, coverage >= 95 %). A double-sided robot at d kg/s
a side is the drain 2 d of the study's one drain axis.
"""
import csv
import math
import sys


def num(x):
    try:
        return float(x)
    except ValueError:
        return math.nan


def main(path):
    rows = [r for r in csv.DictReader(open(path)) if r["status"] == "ok"]
    print("| estimator | sides | drain a side (kg/s) | total drain (kg/s) | max RMS after 3 tags (mm) | at d_t, D (m) | min 2σ coverage | at d_t, D (m) | cells RMS < 1 mm | cells coverage ≥ 95 % |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    totals = {}
    for est in ["window", "load"]:
        for sides in [1, 2]:
            for per_side in [1, 2, 4, 6, 8, 10]:
                total = per_side * sides
                sel = [r for r in rows if r["estimator"] == est and num(r["drain_kgps"]) == total]
                if not sel:
                    continue
                rms = [(num(r["radius_rms_error_after_3_tags_m"]), r) for r in sel]
                cov = [(num(r["radius_coverage_2sigma"]), r) for r in sel]
                w_rms = max(rms, key=lambda x: x[0] if x[0] == x[0] else -1)
                w_cov = min(cov, key=lambda x: x[0] if x[0] == x[0] else 2)
                ok_rms = sum(1 for x, _ in rms if x < 1e-3)
                ok_cov = sum(1 for x, _ in cov if x >= 0.95)
                t = totals.setdefault((est, sides), [0.0, 2.0, 0, 0, 0])
                t[0] = max(t[0], w_rms[0]); t[1] = min(t[1], w_cov[0])
                t[2] += ok_rms; t[3] += ok_cov; t[4] += len(sel)
                print(f"| {est} | {sides} | {per_side} | {total} | {1e3 * w_rms[0]:.3f} | "
                      f"{w_rms[1]['d_t_m']}, {w_rms[1]['reader_d_m']} | {w_cov[0]:.3f} | "
                      f"{w_cov[1]['d_t_m']}, {w_cov[1]['reader_d_m']} | {ok_rms}/{len(sel)} | {ok_cov}/{len(sel)} |")
    print()
    print("| estimator | sides | max RMS after 3 tags (mm) | min 2σ coverage | cells RMS < 1 mm | cells coverage ≥ 95 % |")
    print("|---|---|---|---|---|---|")
    for (est, sides), t in totals.items():
        print(f"| {est} | {sides} | {1e3 * t[0]:.3f} | {t[1]:.3f} | {t[2]}/{t[4]} | {t[3]}/{t[4]} |")


if __name__ == "__main__":
    main(sys.argv[1])
