"""Corridors unlike ``corridor_crossing``: how far the second pass's settings carry (docs/dynamic.md).

Walkers that turn round in open space (not at a wall), faster than the robot (up to 1.3 m/s), a
0.2 m robot with 0.4 m steps in a 4 m corridor; and a 3.5 m corridor crossed wall to wall. 100
seeds each, AAHP with scan sensing (and once with world sensing). Prints one line per setting.

Usage::

    python benches/python/corridor_variants.py
"""

import collections
import random
import concurrent.futures as cf
import numpy as np, aahp
from aahp import _aahp
from aahp.random_maps import _reachable

def corridor(seed, L=30.0, H=4.0, r=0.2, lidar=3.5, step=0.4, vmax=1.3, nw=(4, 8), wall_to_wall=False, sensing="scan"):
    for attempt in range(50):
        rng = random.Random(f"var/{seed}/{attempt}/{H}/{r}")
        world = aahp.World(size=(L, H))
        boxes = []
        while len(boxes) < 2:
            w_, h_ = rng.uniform(0.4, 1.0), rng.uniform(0.4, 1.2)
            x = rng.uniform(5, L - 5); y = rng.choice([0.0, H - h_])
            if all(abs(x - b.x0) > 3 for b in boxes): boxes.append(aahp.Rect(x, y, x + w_, y + h_))
        movers = []
        for i in range(rng.randint(*nw)):
            rad = rng.uniform(0.2, 0.35); x = rng.uniform(4, L - 4)
            y0, y1 = (rad + 0.05, H - rad - 0.05) if wall_to_wall else (rng.uniform(rad, 1.0), rng.uniform(H - 1.0, H - rad))
            movers.append(aahp.Mover(aahp.Circle(x, y0, rad), waypoints=[(x + rng.uniform(-1, 1), y1)], speed=rng.uniform(0.4, vmax),
                                     offset=rng.uniform(0, 8), name=f"w{i}"))
        try:
            sc = aahp.Scenario.for_robot(world, (1.2, H / 2, 0.0), (L - 1.2, H / 2), radius=r, lidar_range=lidar, step_length=step,
                                         unknown=tuple(boxes), movers=tuple(movers), sensing=sensing)
        except _aahp.ScenarioError:
            continue
        if _reachable(sc): return sc
    raise RuntimeError

def run(a):
    seed, kw = a
    sc = corridor(seed, **kw)
    r = aahp.simulate(sc, "aahp")
    return r.outcome, r.collisions > 0, r.time

if __name__ == "__main__":
    for kw in [dict(), dict(r=0.3, H=5.0, step=0.5), dict(wall_to_wall=True, H=3.5), dict(sensing="world")]:
        with cf.ProcessPoolExecutor(2) as ex:
            res = list(ex.map(run, [(s, kw) for s in range(100)]))
        c = collections.Counter(o for o, _, _ in res)
        print(kw, dict(c), "collided", sum(h for _, h, _ in res), "med time %.0f" % np.median([t for o, _, t in res if o == "reached"]), flush=True)
