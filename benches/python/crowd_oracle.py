"""A lower bound on the CrowdNav target cell's time to goal: the earliest arrival of a robot that
knows the humans' whole future (``docs/crowds.md``, "Aiming past the crowd").

In the invisible setting the humans' motion does not depend on the robot, so it is recorded once
(the robot sent away, out of the crossing) and searched exhaustively: the robot's disc (0.3 m)
moves on a lattice of ``--cell`` m, at most 0.25 m (1 m/s) per 0.25 s step in any lattice
direction or not at all, and a step is allowed when its relative motion to every human keeps the
centres more than ``0.6 + --margin`` m apart. A breadth-first search over the steps gives the
first step ending within the robot's radius of the goal (CrowdNav's count). The lattice makes it
an upper bound on the true optimum, and the margin a bound for a robot that keeps that much
room; no planner that must guess the humans' future can do better.

Usage::

    python benches/python/crowd_oracle.py [--seeds 0 40] [--cell 0.0625] [--margin 0.0]
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses

import numpy as np

import aahp
from aahp.crowd_worlds import circle_crossing

STEP_TIME = 0.25
REACH = 0.25


def _gap(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Closest distance between points moving linearly a -> b and c -> d over one step."""
    p, v = a - c, (b - a) - (d - c)
    vv = (v * v).sum(-1)
    t = np.clip(-(p * v).sum(-1) / np.where(vv > 0, vv, 1.0), 0.0, 1.0)
    return np.hypot(*(p + t[..., None] * v).T)


def earliest(seed: int, cell: float, margin: float) -> float:
    sc = circle_crossing(seed)
    away = dataclasses.replace(sc, goal=(14.0, -14.0), stop_on_collision=False)
    tracks = [np.asarray(m) for m in aahp.simulate(away, "pure-pursuit").mover_paths]

    def humans(t: float) -> np.ndarray:
        return np.array([[np.interp(t, m[:, 0], m[:, 1]), np.interp(t, m[:, 0], m[:, 2])] for m in tracks])

    xs = np.arange(-5.0, 5.0 + 1e-9, cell)
    n = len(xs)
    k = int(np.ceil(REACH / cell))
    moves = [(i, j) for i in range(-k, k + 1) for j in range(-k, k + 1) if (i * i + j * j) * cell * cell <= REACH**2 + 1e-12]
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    at_goal = np.hypot(X - sc.goal[0], Y - sc.goal[1]) < sc.robot_radius
    reach = np.zeros((n, n), bool)
    reach[np.argmin(abs(xs - sc.start[0])), np.argmin(abs(xs - sc.start[1]))] = True
    limit = 2.0 * sc.robot_radius + margin
    for step in range(int(sc.time_limit / STEP_TIME)):
        h0, h1 = humans(step * STEP_TIME), humans((step + 1) * STEP_TIME)
        new = np.zeros_like(reach)
        I, J = np.nonzero(reach)
        for di, dj in moves:
            a, b = I + di, J + dj
            ok = (a >= 0) & (a < n) & (b >= 0) & (b < n)
            src = np.stack([xs[I[ok]], xs[J[ok]]], -1)
            dst = np.stack([xs[a[ok]], xs[b[ok]]], -1)
            safe = np.ones(len(src), bool)
            for c, d in zip(h0, h1):
                safe &= _gap(src, dst, c, d) > limit
            new[a[ok][safe], b[ok][safe]] = True
        reach = new
        if (reach & at_goal).any():
            return (step + 1) * STEP_TIME
    return float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs=2, default=(0, 40), metavar=("FIRST", "END"))
    ap.add_argument("--cell", type=float, default=0.0625)
    ap.add_argument("--margin", type=float, default=0.0)
    args = ap.parse_args()
    seeds = range(*args.seeds)
    with cf.ProcessPoolExecutor(2) as ex:
        times = list(ex.map(earliest, seeds, [args.cell] * len(seeds), [args.margin] * len(seeds)))
    t = np.array(times)
    print(f"seeds {seeds.start}-{seeds.stop - 1}, cell {args.cell} m, margin {args.margin} m: "
          f"earliest arrival mean {np.nanmean(t):.2f} s, median {np.nanmedian(t):.2f} s, "
          f"{int(np.isnan(t).sum())} with no way within the time limit")


if __name__ == "__main__":
    main()
