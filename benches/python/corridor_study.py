"""Issue 10's bar and what each part of the second pass adds (``docs/dynamic.md``, "Second pass").

Runs AAHP in ``corridor_crossing(seed)`` worlds (4-8 walkers crossing a 40 x 5 m corridor, two
boxes the map does not know; the 0.25 m robot, 3.5 m lidar, 0.5 m steps) on development seeds
(5000-5199, among the 400 used while choosing the settings) and held-out seeds (9000-9199, run once at the
end), with the default settings and with one part switched off at a time, plus the random
``dynamic`` rooms. Prints a Markdown table with Wilson 95% intervals.

Usage::

    python benches/python/corridor_study.py [--quick]
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures as cf
import dataclasses
import time

import numpy as np

import aahp
from aahp.claims import wilson
from aahp.dynamic_worlds import corridor_crossing, dynamic

VARIANTS = {
    "default (scan)": {},
    "world sensing": {"sensing": "world"},
    "no wall images (predict=linear)": {"predict": "linear"},
    "no growth (track_growth=0)": {"track_growth": 0.0},
    "one scan per decision (scan_rate=2)": {"scan_rate": 2.0},
    "loops counted among walkers": {"traffic_loops": True},
}


def _run(args: tuple[str, int, dict]) -> tuple[str, bool, float]:
    kind, seed, kw = args
    sc = corridor_crossing(seed, sensing="scan") if kind == "corridor" else dynamic(seed, "high", sensing="scan")
    r = aahp.simulate(dataclasses.replace(sc, **kw), "aahp")
    return r.outcome, r.collisions > 0, r.time


def outcome_cells(res: list) -> str:
    """Table cells of episodes ``(outcome, collided, time, ...)``: reached % and collision % with
    Wilson 95% intervals, median time to goal, the other outcomes."""
    n = len(res)
    c = collections.Counter(r[0] for r in res)
    reached = c["reached"]
    coll = sum(r[1] for r in res)
    t = np.median([r[2] for r in res if r[0] == "reached"]) if reached else float("nan")
    lo, hi = wilson(reached, n)
    clo, chi = wilson(coll, n)
    other = ", ".join(f"{k} {v}" for k, v in sorted(c.items()) if k not in ("reached", "collision"))
    return (f"{100 * reached / n:.1f} ({100 * lo:.1f}-{100 * hi:.1f}) | "
            f"{100 * coll / n:.1f} ({100 * clo:.1f}-{100 * chi:.1f}) | {t:.1f} | {other or '-'}")


def _row(name: str, seeds: range, kind: str, kw: dict, ex: cf.Executor) -> str:
    res = list(ex.map(_run, [(kind, s, kw) for s in seeds], chunksize=4))
    return f"| {name} | {seeds.start}-{seeds.stop - 1} | {outcome_cells(res)} |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="40 seeds per row")
    a = ap.parse_args()
    k = 40 if a.quick else None
    dev = range(5000, 5000 + (k or 200))
    held = range(9000, 9000 + (k or 200))
    t0 = time.time()
    print("| corridors, AAHP | seeds | reached % (95% CI) | collision % (95% CI) | median time to goal (s) | other outcomes |")
    print("|---|---|---|---|---|---|")
    with cf.ProcessPoolExecutor(2) as ex:
        print(_row("default (scan), held out", held, "corridor", {}, ex), flush=True)
        print(_row("world sensing, held out", held, "corridor", {"sensing": "world"}, ex), flush=True)
        for name, kw in VARIANTS.items():
            print(_row(name, dev, "corridor", kw, ex), flush=True)
        print(_row("default (scan), high-density rooms", range(0, k or 200), "room", {}, ex), flush=True)
        print(_row("world sensing, high-density rooms", range(0, k or 200), "room", {"sensing": "world"}, ex), flush=True)
    print(f"\n({time.time() - t0:.0f} s on {cf.ProcessPoolExecutor()._max_workers} CPUs, 2 worker processes)")


if __name__ == "__main__":
    main()
