"""The cost of one ``aahp.Navigator.tick`` through Python (issue "One navigation stack in the core").

A host loop of its own drives a unicycle robot through the pole field of
``benches/python/pole_field.py`` (a 270-ray, 10 m lidar over 270 degrees; tracking and
re-planning on: ``sensing="scan"``, ``replan="blocked"``, the default ``predict="auto"``) and
through ``corridor_crossing`` worlds (8 walkers), scanning at 10 Hz and ticking at 20 Hz. Only
the ``tick`` call is timed (the ``LaserScan`` built from the ranges included; the simulated
lidar, the kinematics and the checks are the host's). Prints the median and the 90th
percentile of ticks with a scan and between scans.

Usage::

    python benches/python/navigator_tick.py [--worlds 5] [--ticks 400] [--planner aahp|dwa|...]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import aahp
from aahp.dynamic_worlds import corridor_crossing

sys.path.insert(0, str(Path(__file__).parent))
from pole_field import poles  # noqa: E402


def run(sc: aahp.Scenario, ticks: int, planner: str = "aahp") -> tuple[list[float], list[float]]:
    nav = aahp.Navigator(sc, planner)
    scene = aahp.sim._scene(sc)
    sensor = scene if scene is not None else sc.world
    fov, n = sc.lidar
    inc = fov / (n - 1)
    pose, vel, t, dt = sc.start, (0.0, 0.0), 0.0, 1.0 / sc.control_rate
    with_scan, between = [], []
    for k in range(ticks):
        if scene is not None and sc.movers:
            scene.set_moving([m.shape_at(t)._flat() for m in sc.movers])
        ranges = sensor.scan(pose, fov, n, sc.sensor_range) if k % 2 == 0 else None
        t0 = time.perf_counter()
        scan = aahp.LaserScan(ranges, -0.5 * fov, inc, sc.sensor_range) if ranges is not None else None
        cmd = nav.tick(t, pose, vel, scan)
        (with_scan if ranges is not None else between).append(time.perf_counter() - t0)
        if cmd.status in ("reached", "stuck"):
            break
        vel = (cmd.v, cmd.w)
        pose = aahp._aahp.unicycle_integrate(pose, vel, dt)
        t += dt
    return with_scan, between


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", type=int, default=5)
    ap.add_argument("--ticks", type=int, default=400)
    ap.add_argument("--planner", default="aahp")
    args = ap.parse_args()
    lidar = {"lidar_fov": 1.5 * math.pi, "lidar_rays": 270, "kinematics": "unicycle"}
    cases = {
        "pole field (270 rays, 10 m)": [dataclasses.replace(poles(1000 + s), **lidar) for s in range(args.worlds)],
        "corridor_crossing, 8 walkers": [
            dataclasses.replace(corridor_crossing(5000 + s, n_workers=8), kinematics="unicycle") for s in range(args.worlds)
        ],
    }
    print("| world | ticks with a scan: median (p90) us | ticks between scans: median (p90) us |")
    print("|---|---|---|")
    for name, scs in cases.items():
        a, b = [], []
        for sc in scs:
            x, y = run(sc, args.ticks, args.planner)
            a += x
            b += y
        q = lambda v: (1e6 * statistics.median(v), 1e6 * float(np.quantile(v, 0.9)))  # noqa: E731
        print(f"| {name} | {q(a)[0]:.0f} ({q(a)[1]:.0f}) | {q(b)[0]:.0f} ({q(b)[1]:.0f}) |", flush=True)


if __name__ == "__main__":
    main()
