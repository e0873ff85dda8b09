#!/usr/bin/env python3
"""Reads an LCM log written by `furrow run --lcm-log LOG` (or by
furrow-controller) and plots the pose samples and the speed commands.

    build/apps/furrow run config/scenarios/lego_tractor.yaml --out out/log_run --lcm-log run.lcmlog
    .venv/bin/python examples/read_log.py run.lcmlog [--out read_log.png]

Prints each channel with its message type and count, then draws the pose
sensor's path and the commanded speed over time.
"""
import argparse

import furrow


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", help="the LCM log")
    ap.add_argument("--out", default="read_log.png", help="the figure (PNG)")
    args = ap.parse_args()

    frames = furrow.read_lcm_log(args.log, as_frames=True)
    unknown = frames.pop(None, {})
    for channel, frame in sorted(frames.items()):
        print(f"{channel:18s} {frame.attrs['type']:20s} {len(frame):7d} messages")
    for channel, n in sorted(unknown.items()):
        print(f"{channel:18s} {'(not a Furrow type)':20s} {n:7d} messages")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_path, ax_speed) = plt.subplots(1, 2, figsize=(10, 4))
    if "FURROW_POSE" in frames:
        pose = frames["FURROW_POSE"]
        pose = pose[pose["valid"]]
        ax_path.plot(pose["x_m"], pose["y_m"], ".", markersize=2)
    ax_path.set_xlabel("x (m)")
    ax_path.set_ylabel("y (m)")
    ax_path.set_aspect("equal", adjustable="datalim")
    ax_path.set_title("pose samples")
    if "FURROW_COMMAND" in frames:
        cmd = frames["FURROW_COMMAND"]
        ax_speed.step(cmd["log_utime"] * 1e-6, cmd["speed_cmd_mps"], where="post")
    ax_speed.set_xlabel("t (s)")
    ax_speed.set_ylabel("speed command (m/s)")
    ax_speed.set_title("commands")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
