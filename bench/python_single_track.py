#!/usr/bin/env python3
"""What a user would otherwise write: a closed-loop single-track run in
Python with scipy, for comparison with Furrow's asubot_route.

A dynamic bicycle (linear tyres, first-order steering and speed servos:
x, y, yaw, u, v, r, steer) at the ASuBot's parameters drives
config/scenarios/asubot_route.yaml's 79 s of route-like driving: a
heading-error controller at 20 Hz steers towards a point 2 m ahead on a
sinusoidal lane, and scipy's solve_ivp (RK45, rtol 1e-6, atol 1e-9)
integrates each 50 ms tick with the command held, restarting at every
tick, the usual way to couple a discrete controller to solve_ivp.

    python3 bench/python_single_track.py [--repetitions N]

Prints the median wall time and real-time factor. Needs numpy and scipy.
"""

import argparse
import math
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

M, IZ, L, A = 226.0, 120.0, 1.2, 0.55   # kg, kg m^2, m, m (CG to front)
B = L - A
CF, CR = 2 * 20000.0, 2 * 20000.0        # cornering stiffness per axle
TAU_S, TAU_D, STEER_MAX = 0.15, 0.5, math.radians(30)
SPEED, PERIOD, DURATION = 1.5, 0.05, 79.1


def rhs(_t, s, steer_cmd, speed_cmd):
    x, y, yaw, u, v, r, d = s
    u_eff = max(u, 0.3)
    af = d - math.atan2(v + A * r, u_eff)
    ar = -math.atan2(v - B * r, u_eff)
    fyf, fyr = CF * af, CR * ar
    du = (speed_cmd - u) / TAU_D + v * r
    dv = (fyf * math.cos(d) + fyr) / M - u * r
    dr = (A * fyf * math.cos(d) - B * fyr) / IZ
    dd = (max(-STEER_MAX, min(STEER_MAX, steer_cmd)) - d) / TAU_S
    return [u * math.cos(yaw) - v * math.sin(yaw),
            u * math.sin(yaw) + v * math.cos(yaw), r, du, dv, dr, dd]


def lane(xq):
    return 2.0 * math.sin(xq / 8.0)


def controller(s):
    x, y, yaw = s[0], s[1], s[2]
    xa = x + 2.0
    target = math.atan2(lane(xa) - y, xa - x)
    err = math.atan2(math.sin(target - yaw), math.cos(target - yaw))
    return 1.2 * err


def run():
    s = np.array([0.0, 0.0, 0.0, SPEED, 0.0, 0.0, 0.0])
    t, xte_max = 0.0, 0.0
    ticks = int(round(DURATION / PERIOD))
    for _ in range(ticks):
        steer = controller(s)
        sol = solve_ivp(rhs, (t, t + PERIOD), s, method="RK45", rtol=1e-6,
                        atol=1e-9, args=(steer, SPEED))
        s = sol.y[:, -1]
        t += PERIOD
        xte_max = max(xte_max, abs(s[1] - lane(s[0])))
    return xte_max


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repetitions", type=int, default=5)
    args = p.parse_args()
    walls = []
    for _ in range(args.repetitions):
        t0 = time.perf_counter()
        xte = run()
        walls.append(time.perf_counter() - t0)
    w = statistics.median(walls)
    print(f"python+scipy single track: {DURATION:.1f} s simulated, median "
          f"{w:.3f} s wall over {args.repetitions} runs, real-time factor "
          f"{DURATION / w:.0f} (max lane error {xte:.3f} m)")


if __name__ == "__main__":
    main()
