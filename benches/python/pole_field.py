"""Issue 16's pole field: a static world the map does not know, seen by a moving robot.

An empty 8 x 16 m map, 40 unknown poles (r = 0.1 m) in its middle third, the 0.25 m robot with a
10 m lidar and scan sensing, ``replan="blocked"``. A tracker that takes the robot's view of the
static poles for moving obstacles grows their discs over the prediction and closes the gaps (the
robot loops in front of the field). Prints outcome counts, the median of the episodes'
``time_per_step`` and, with ``--profile``, the share of the tracker and of ``blocked()``.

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
    """Seconds of the episodes' loops spent in the tracker (``ScanTracker.observe`` between
    decisions and ``update`` at them) and in the replanner's ``observe`` and ``blocked()``,
    timed by wrapping the Python entry points."""
    from aahp import replan, tracking

    spent: dict[str, float] = collections.defaultdict(float)

    def timed(cls: type, name: str, key: str) -> None:
        f = getattr(cls, name)

        def g(self, *a, **k):  # type: ignore[no-untyped-def]
            t0 = time.perf_counter()
            try:
                return f(self, *a, **k)
            finally:
                spent[key] += time.perf_counter() - t0

        setattr(cls, name, g)

    timed(tracking.ScanTracker, "observe", "tracker")
    timed(tracking.ScanTracker, "update", "tracker")
    timed(replan.Replanner, "observe", "memory observe")
    timed(replan.Replanner, "blocked", "blocked")
    loop = 0.0
    steps: list[float] = []
    for s in seeds:
        res = aahp.simulate(poles(s, predict=predict), "aahp")
        loop += res.time_per_step * max(res.steps, 1)
        steps.append(res.time_per_step)
    parts = ", ".join(f"{k} {v:.2f} s ({100 * v / loop:.0f}%)" for k, v in sorted(spent.items()))
    return (f"pole field seeds {seeds.start}-{seeds.stop - 1}, predict={predict}: loop {loop:.2f} s, "
            f"median time_per_step {1e3 * statistics.median(steps):.1f} ms; {parts}")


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
