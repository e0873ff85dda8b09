#!/usr/bin/env python3
"""Sweeps the ASuBot's cruise speed on its route and plots the largest
cross-track error against it.

    .venv/bin/python examples/sweep_speed.py [--out sweep_speed.png]

Each run is furrow.run on the scenario loaded with one override; nothing
is written but the figure. Prints one line per speed: the speed, the
largest and the mean cross-track error, and whether the route was
completed.
"""
import argparse
import os

import numpy as np

import furrow

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "config", "scenarios", "asubot_route.yaml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="sweep_speed.png", help="the figure (PNG)")
    ap.add_argument("--scenario", default=SCENARIO)
    args = ap.parse_args()

    speeds = np.round(np.arange(1.0, 2.01, 0.2), 2)
    xte_max = []
    print("speed_mps  xte_max_m  xte_mean_m  route_complete")
    for v in speeds:
        sc = furrow.load_scenario(args.scenario, overrides={"controller.cruise_speed_mps": float(v)})
        s = furrow.run(sc).summary
        xte_max.append(s["xte_max_m"])
        print(f"{v:9.2f}  {s['xte_max_m']:9.4f}  {s['xte_mean_m']:10.4f}  {s['route_complete']}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(speeds, xte_max, "o-")
    ax.set_xlabel("cruise speed (m/s)")
    ax.set_ylabel("largest cross-track error (m)")
    ax.set_title("ASuBot on its route: tracking error against speed")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
