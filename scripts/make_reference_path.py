#!/usr/bin/env python3
"""Writes a synthetic recorded path for config/scenarios/lego_open_loop.yaml.

An independent implementation of the kinematic bicycle with the same
actuator laws as Furrow's KinematicBicycle (rate-limited first-order steering
servo, first-order drive lag), integrated with classical RK4 at 1 ms and
driven by the same recorded commands (zero-order hold). Furrow's playback of
those commands must reproduce this path; the scenario's validation section
reports the difference. It is a cross-check of two implementations, not a
field recording.

Usage: scripts/make_reference_path.py COMMANDS.csv OUT.csv
"""
import csv
import math
import sys

# config/vehicles/lego_nxt.{urdf,yaml}
L = 0.18
STEER_MAX = 0.5236
STEER_RATE = 2.0
STEER_TAU = 0.05
SPEED_MAX = 0.40
DRIVE_TAU = 0.10


def clamp(v, lo, hi):
    return lo if v < lo else hi if v > hi else v


def rhs(s, cmd):
    x, y, yaw, d, u = s
    speed_cmd, steer_cmd = cmd
    target = clamp(steer_cmd, -STEER_MAX, STEER_MAX)
    return [u * math.cos(yaw), u * math.sin(yaw), u * math.tan(d) / L,
            clamp((target - d) / STEER_TAU, -STEER_RATE, STEER_RATE),
            (clamp(speed_cmd, -SPEED_MAX, SPEED_MAX) - u) / DRIVE_TAU]


def main():
    lines = [l for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
    rows = list(csv.DictReader(lines))
    times = [float(r["t"]) for r in rows]
    cmds = [(float(r["speed"]), float(r["steer"])) for r in rows]
    dt = 1e-3
    t_end = times[-1] + 5.0
    s = [0.0, 0.0, 0.0, 0.0, 0.0]
    out = open(sys.argv[2], "w")
    out.write("# synthetic: independent RK4 kinematic bicycle, see "
              "scripts/make_reference_path.py\n")
    out.write("t,x,y,yaw\n")
    n = int(round(t_end / dt))
    k = 0
    for i in range(n + 1):
        t = i * dt
        if i % 100 == 0:  # 10 Hz, like an RTK receiver
            out.write("%.3f,%.9f,%.9f,%.9f\n" % (t, s[0], s[1], s[2]))
        while k + 1 < len(times) and times[k + 1] <= t + 1e-12:
            k += 1
        cmd = cmds[k] if t + 1e-12 >= times[0] else (0.0, 0.0)
        k1 = rhs(s, cmd)
        k2 = rhs([a + dt / 2 * b for a, b in zip(s, k1)], cmd)
        k3 = rhs([a + dt / 2 * b for a, b in zip(s, k2)], cmd)
        k4 = rhs([a + dt * b for a, b in zip(s, k3)], cmd)
        s = [a + dt / 6 * (b + 2 * c + 2 * d + e)
             for a, b, c, d, e in zip(s, k1, k2, k3, k4)]


if __name__ == "__main__":
    main()
