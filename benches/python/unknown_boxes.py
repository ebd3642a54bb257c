"""A static world the map does not know, made of boxes and walls larger than a walker.

An empty 12 x 12 m map; 3-7 boxes the map does not have (sides 0.3-3 m, some long and thin like
walls), placed between the start (1.5, 1.5) and the goal (10.5, 10.5) so that the goal stays
reachable; a 0.3 m robot with a 3.5 m, 360-ray lidar over 359 degrees, scan sensing,
``replan="blocked"``, every other value at its default. The tracker should see structure, not
movers (the pole field, ``pole_field.py``, covers obstacles thinner than a walker). Prints
outcome counts.

Usage::

    python benches/python/unknown_boxes.py [--seeds 0:100] [--kinematics jump|unicycle] [--planner aahp]
"""

from __future__ import annotations

import argparse
import collections
import math

import numpy as np

import aahp


def boxes(seed: int, **kw: object) -> aahp.Scenario:
    """The unknown-boxes scenario of ``seed`` (the goal reachable round the boxes)."""
    rng = np.random.default_rng(seed)
    size = 12.0
    start, goal = (1.5, 1.5, math.pi / 4), (10.5, 10.5)
    while True:
        rects = []
        for _ in range(int(rng.integers(3, 8))):
            w, h = rng.uniform(0.3, 3.0), rng.uniform(0.3, 1.0)
            if rng.random() < 0.5:
                w, h = h, w
            x, y = rng.uniform(2.5, size - 2.5 - w), rng.uniform(2.5, size - 2.5 - h)
            rects.append(aahp.Rect(x, y, x + w, y + h))
        truth = aahp.World(size=(size, size), obstacles=rects)
        try:
            aahp.Scenario(truth, start=start, goal=goal, robot_radius=0.3, sensor_range=3.5,
                          step_length=0.5).reference_path()
        except aahp.AahpError:
            continue
        if min(float(truth.clearance(p)) for p in (start[:2], goal)) > 0.6:
            break
    fields = dict(sensing="scan", unknown=rects, replan="blocked")
    fields.update(kw)
    return aahp.Scenario(aahp.World(size=(size, size)), start=start, goal=goal, robot_radius=0.3,
                         sensor_range=3.5, step_length=0.5, **fields)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0:100")
    ap.add_argument("--kinematics", default="jump", choices=("jump", "unicycle"))
    ap.add_argument("--planner", default="aahp")
    a = ap.parse_args()
    lo, hi = (int(v) for v in a.seeds.split(":"))
    out = collections.Counter()
    collided = 0
    for s in range(lo, hi):
        r = aahp.simulate(boxes(s, kinematics=a.kinematics), a.planner)
        out[r.outcome] += 1
        collided += r.collisions > 0
    print(f"unknown boxes seeds {lo}-{hi - 1}, {a.planner}, {a.kinematics}: {dict(sorted(out.items()))}, "
          f"episodes with a collision {collided}")


if __name__ == "__main__":
    main()
