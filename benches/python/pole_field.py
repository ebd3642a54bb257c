"""Issue 16's pole field: a static world the map does not know, seen by a moving robot.

An empty 8 x 16 m map, 40 unknown poles (r = 0.1 m) in its middle third, the 0.25 m robot with a
10 m lidar and scan sensing, ``replan="blocked"``. A tracker that takes the robot's view of the
static poles for moving obstacles grows their discs over the prediction and closes the gaps (the
robot loops in front of the field). Prints outcome counts, the median of the episodes'
``time_per_step`` and, with ``--profile``, the time per step with the tracker and the memory
switched off in turn.

Usage::

    python benches/python/pole_field.py [--seeds 1000:1200] [--predict auto|none] [--profile] [--jobs 2]
        [--kinematics jump|unicycle] [--planner aahp|dwa|...]
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures as cf
import math
import statistics
import time

import numpy as np

import aahp


def poles(seed: int, n: int = 40, r: float = 0.1, W: float = 8.0, L: float = 16.0, **kw: object) -> aahp.Scenario:
    """The pole-field scenario of issue 16 for ``seed`` (40 poles fit; more may not)."""
    rng = np.random.default_rng(seed)
    pts: list[tuple[float, float]] = []
    while len(pts) < n:
        x, y = rng.uniform(0.5, W - 0.5), rng.uniform(5.0, 11.0)
        if all(math.dist((x, y), p) > 0.75 for p in pts):
            pts.append((x, y))
    fields = dict(sensing="scan", unknown=[aahp.Circle(x, y, r) for x, y in pts], replan="blocked")
    fields.update(kw)
    return aahp.Scenario.for_robot(aahp.World(size=(W, L)), start=(W / 2, 2.0, math.pi / 2), goal=(W / 2, L - 2.0),
                                   radius=0.25, lidar_range=10.0, **fields)


def _run(args: tuple[int, str, str, str]) -> tuple[str, int, float, int]:
    seed, predict, kinematics, planner = args
    res = aahp.simulate(poles(seed, predict=predict, kinematics=kinematics), planner)
    return res.outcome, res.collisions, res.time_per_step, res.steps


def _profile(seeds: range, predict: str) -> str:
    """Where a step goes: the median ``time_per_step`` of the same episodes with the tracker
    and the memory on (the defaults), without the memory (``replan="never"``), without the
    tracker (``predict="none"``) and without either. Perception and memory run inside the core
    navigator's tick, so their share is the difference (the episodes themselves differ a little
    too: a robot that tracks nothing decides less often)."""
    rows = []
    for label, kw in (("defaults", {}), ("replan='never'", dict(replan="never")),
                      ("predict='none'", dict(predict="none")),
                      ("neither", dict(predict="none", replan="never"))):
        kw.setdefault("predict", predict)
        steps = [aahp.simulate(poles(s, **kw), "aahp").time_per_step for s in seeds]
        rows.append(f"{label} {1e3 * statistics.median(steps):.2f} ms")
    return f"pole field seeds {seeds.start}-{seeds.stop - 1}, median time_per_step: " + ", ".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1000:1200")
    ap.add_argument("--predict", default="auto")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--kinematics", default="jump", choices=("jump", "unicycle"))
    ap.add_argument("--planner", default="aahp")
    a = ap.parse_args()
    lo, hi = (int(v) for v in a.seeds.split(":"))
    seeds = range(lo, hi)
    if a.profile:
        print(_profile(seeds, a.predict))
        return
    t0 = time.time()
    with cf.ProcessPoolExecutor(a.jobs) as ex:
        res = list(ex.map(_run, [(s, a.predict, a.kinematics, a.planner) for s in seeds], chunksize=2))
    c = collections.Counter(r[0] for r in res)
    collided = sum(r[1] > 0 for r in res)
    tps = statistics.median(r[2] for r in res)
    print(f"pole field seeds {lo}-{hi - 1}, {a.planner}, {a.kinematics}, predict={a.predict}: n={len(res)} "
          f"{dict(sorted(c.items()))}, episodes with a collision {collided}, "
          f"median time_per_step {1e3 * tps:.1f} ms, median steps {statistics.median(r[3] for r in res):.0f} "
          f"({time.time() - t0:.0f} s wall)")


if __name__ == "__main__":
    main()
