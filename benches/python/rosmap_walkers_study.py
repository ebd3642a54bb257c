"""Walkers and a box the map does not know on real building maps (``docs/dynamic.md``,
"Walkers on the ROS maps").

Runs ``rosmap_walkers(seed)`` worlds (the ROS-map problems of ``random_scenarios("rosmaps", ...)``:
a 0.2-0.3 m robot with a 3.5 m, 360-ray lidar and 0.5 m steps, plus 2-6 walkers on A* routes of
the map and a box on the robot's route) for AAHP with scan and with world sensing, its two
ablations and the baselines, on held-out seeds never used while choosing any setting. Prints a
Markdown table with Wilson 95% intervals.

Usage::

    python benches/python/rosmap_walkers_study.py [--seeds N] [--first S] [--image DIR]
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures as cf
import dataclasses
import time

import numpy as np

import aahp
from aahp.dynamic_worlds import rosmap_walkers
from corridor_study import outcome_cells  # benches/python: the same table cells

ROWS = {
    "AAHP, scan sensing": ("aahp", {}),
    "AAHP, scan, lead_time 0 (the target not turned, before)": ("aahp", {"lead_time": 0.0}),
    "AAHP, world sensing": ("aahp", {"sensing": "world"}),
    "AAHP, scan, replan=blocked": ("aahp", {"replan": "blocked"}),
    "AHP with W_obj1 on the A* target (fixed weights), scan": ("ahp-astar", {}),
    "pure pursuit of the A* path, scan": ("pure-pursuit", {"lead_time": 0.0}),  # the baseline that ignores walkers
    "DWA, scan": ("dwa", {}),
}


def _run(args: tuple[int, str, dict]) -> tuple[str, bool, float, str]:
    seed, planner, kw = args
    sc = dataclasses.replace(rosmap_walkers(seed), **kw)
    r = aahp.simulate(sc, planner)
    return r.outcome, r.collisions > 0, r.time, sc.description.split(":")[0]


def _row(name: str, seeds: range, planner: str, kw: dict, ex: cf.Executor) -> tuple[str, list]:
    res = list(ex.map(_run, [(s, planner, kw) for s in seeds], chunksize=4))
    return f"| {name} | {outcome_cells(res)} |", res


BASE = "AAHP, scan sensing"


def _paired(a: list, b: list, what: int) -> str:
    """Mean paired difference ``a - b`` of reached (``what=0``) or collided (1), in points."""
    if what == 0:
        d = np.array([(x[0] == "reached") - (y[0] == "reached") for x, y in zip(a, b)], float)
    else:
        d = np.array([float(x[1]) - float(y[1]) for x, y in zip(a, b)])
    rng = np.random.default_rng(0)
    boot = d[rng.integers(0, len(d), (10_000, len(d)))].mean(axis=1)
    lo, hi = np.percentile(boot, [2.5, 97.5])
    return f"{100 * d.mean():+.1f} ({100 * lo:+.1f} to {100 * hi:+.1f})"


def image(directory: str, seed: int = 18) -> str:
    """``dynamic_rosmap.png``: AAHP with scan sensing in ``rosmap_walkers(seed)`` (a depot world
    with 6 walkers and a box, a development seed), drawn with ``plot_dynamic_run``."""
    import os

    import matplotlib

    matplotlib.use("Agg")
    from aahp.plotting import plot_dynamic_run

    sc = rosmap_walkers(seed)
    res = aahp.simulate(sc, "aahp")
    fig = plot_dynamic_run(sc, res, snapshots=6, zoom=3.0)
    path = os.path.join(directory, "dynamic_rosmap.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    return f"{path}: {sc.description}: {res.outcome}, {res.steps} steps, {res.time:.1f} s, min clearance {res.min_clearance:.3f} m"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=200, help="number of worlds (default: %(default)s)")
    ap.add_argument("--first", type=int, default=20000, help="first seed (default: %(default)s, held out)")
    ap.add_argument("--image", metavar="DIR", help="only draw dynamic_rosmap.png into DIR")
    a = ap.parse_args()
    if a.image:
        print(image(a.image))
        return
    seeds = range(a.first, a.first + a.seeds)
    t0 = time.time()
    print(f"{a.seeds} worlds, seeds {seeds.start}-{seeds.stop - 1}\n")
    print("| planner | reached % (95% CI) | collision % (95% CI) | median time to goal (s) | other outcomes |")
    print("|---|---|---|---|---|")
    per_map: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    rows: dict[str, list] = {}
    with cf.ProcessPoolExecutor(2) as ex:
        for name, (planner, kw) in ROWS.items():
            line, rows[name] = _row(name, seeds, planner, kw, ex)
            print(line, flush=True)
    maps = sorted({m for *_, m in rows[BASE]})
    print("\nPer map, reached / collided of the worlds on that map:\n")
    print("| row | " + " | ".join(f"{m} ({sum(x[3] == m for x in rows[BASE])})" for m in maps) + " |")
    print("|---|" + "---|" * len(maps))
    for name, res in rows.items():
        for o, hit, _, m in res:
            per_map[m]["reached"] += o == "reached"
            per_map[m]["collided"] += hit
        print(f"| {name} | " + " | ".join(f"{per_map[m]['reached']} / {per_map[m]['collided']}" for m in maps) + " |")
        per_map.clear()
    print(f"\nPaired differences on the same worlds, {BASE} minus the row (percentage points, bootstrap 95% "
          "interval over worlds, 10,000 resamples):\n")
    print("| row | reached | collided |")
    print("|---|---|---|")
    for name in ROWS:
        if name != BASE:
            print(f"| {name} | {_paired(rows[BASE], rows[name], 0)} | {_paired(rows[BASE], rows[name], 1)} |")
    print(f"\n({time.time() - t0:.0f} s, 2 worker processes)")


if __name__ == "__main__":
    main()
