"""The crowd-navigation study of ``docs/crowds.md``: CrowdNav's circle and square crossing
(Chen et al. 2019), humans visible or not, 5, 10 and 20 ORCA humans, six robot policies.

Held-out seeds only: 10000-10499 for the target cell (circle crossing, invisible, 5 humans: 500
episodes, CrowdNav's test size), 10000-10099 for every other cell. The settings were chosen on
development seeds 0-99 (circle crossing, invisible, 5 humans; 0-999 for ``predict="orca"``,
``track_growth`` and ``dwell_go_on``), which this script never runs.

Policies: AAHP with the crowd weights (``aahp.crowd_worlds.crowd_planner``) with world and scan
sensing; the fixed-weight ablation (AHP with W_obj1 on AAHP's A* target, ``"ahp-astar"``, as in
``docs/dynamic.md``) with world sensing; DWA, ORCA and pure pursuit with world sensing; the
default AAHP (equal global weights) in the target cell only. World sensing predicts the humans
with the crowd kinds' ``predict="orca"`` (ORCA run forward on the observed crowd), except for ORCA
as the robot's policy, which sees the humans' current positions and velocities (``predict="auto"``:
the paper's ORCA row; pure pursuit ignores the humans either way, and its target is not turned
out of their way: ``lead_time`` 0). Every other policy runs with the crowd kinds' fields
(``lead_time`` 3 s included).

Prints Markdown tables (success, collision, timeout with Wilson 95% intervals, mean time to
goal over the successes, standing on the goal and as CrowdNav counts it, the first step ending
within the robot's radius of the goal; mean discomfort, mean min separation) and writes them
to ``--out``.

Usage::

    python benches/python/crowd_study.py [--quick] [--out crowd_study.md] [--policies "ORCA, world;DWA, world"]
        [--predict auto] [--lead-time 0] [--target-only]
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import time

import numpy as np

import aahp
from aahp.claims import wilson
from aahp.crowd_worlds import circle_crossing, crowd_planner, square_crossing

TARGET = range(10000, 10500)
SECONDARY = range(10000, 10100)

POLICIES = {
    "AAHP, world": ("crowd", "world"),
    "AAHP, scan": ("crowd", "scan"),
    "fixed-weight ablation, world": ("ahp-astar", "world"),
    "DWA, world": ("dwa", "world"),
    "ORCA, world": ("orca", "world"),
    "pure pursuit, world": ("pure-pursuit", "world"),
}

#: Scenario fields a policy runs with besides its kind's: ORCA as the robot's policy takes the
#: humans' current states (the paper's ORCA row), not the ORCA rollout prediction; pure pursuit
#: is the baseline that ignores the humans, so its target is not turned out of their way.
FIELDS = {"orca": {"predict": "auto"}, "pure-pursuit": {"lead_time": 0.0}}


def _episode(args: tuple[str, int, int, bool, str, str, dict]) -> tuple[str, float, float, float, float]:
    kind, seed, n, visible, planner, sensing, extra = args
    make = circle_crossing if kind == "circle" else square_crossing
    fields = {**FIELDS.get(planner, {}), **extra}
    sc = make(seed, n_humans=n, sees_robot=visible, sensing=sensing, **fields)
    p = crowd_planner() if planner == "crowd" else planner
    r = aahp.simulate(sc, p)
    return r.outcome, r.time, r.discomfort, r.min_separation, crowdnav_time(sc, r)


def crowdnav_time(sc: aahp.Scenario, r: aahp.Result) -> float:
    """The time to goal counted as CrowdNav counts it: the end of the first step that leaves the
    robot within its radius of the goal (``nan`` if none does); ``Result.time`` is when it stands
    on the goal."""
    path, times = np.asarray(r.path), np.asarray(r.times)
    near = np.nonzero(np.hypot(path[:, 0] - sc.goal[0], path[:, 1] - sc.goal[1]) < sc.robot_radius)[0]
    return float(times[near[0]]) if len(near) else float("nan")


def _cells(res: list[tuple[str, float, float, float, float]]) -> str:
    n = len(res)
    ok = [r for r in res if r[0] == "reached"]
    out = []
    for k in (sum(r[0] == "reached" for r in res), sum(r[0] == "collision" for r in res),
              sum(r[0] not in ("reached", "collision") for r in res)):
        lo, hi = wilson(k, n)
        out.append(f"{k / n:.3f} ({lo:.3f}-{hi:.3f})")
    t = np.mean([r[1] for r in ok]) if ok else float("nan")
    tc = np.mean([r[4] for r in ok]) if ok else float("nan")
    sep = np.mean([max(r[3], 0.0) for r in res if np.isfinite(r[3])])
    out += [f"{t:.2f}", f"{tc:.2f}", f"{np.mean([r[2] for r in res]):.3f}", f"{sep:.2f}"]
    return " | ".join(out)


HEADER = ("| policy | episodes | success | collision | timeout | time to goal (s) | CrowdNav's count (s) | discomfort | min separation (m) |\n"
          "|---|---|---|---|---|---|---|---|---|")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="20 episodes per cell (a smoke run)")
    ap.add_argument("--out", default=None, help="also write the tables to this Markdown file")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--predict", default=None, choices=("auto", "orca"),
                    help="run every policy with this prediction (auto: the constant-velocity one of before the ORCA rollout)")
    ap.add_argument("--policies", default=None, help="only these policies (names of the tables, separated by ;)")
    ap.add_argument("--target-only", action="store_true", help="the target cell alone")
    ap.add_argument("--lead-time", type=float, default=None,
                    help="run every policy with this lead_time (0: the target not turned, as before it)")
    args = ap.parse_args()
    # Fields every policy runs with, over its own (FIELDS) and its kind's.
    extra = {k: v for k, v in (("predict", args.predict), ("lead_time", args.lead_time)) if v is not None}
    only = None if args.policies is None else {p.strip() for p in args.policies.split(";")}
    target = range(10000, 10020) if args.quick else TARGET
    secondary = range(10000, 10020) if args.quick else SECONDARY
    lines: list[str] = []

    def emit(s: str) -> None:
        print(s, flush=True)
        lines.append(s)

    t0 = time.time()
    with cf.ProcessPoolExecutor(args.workers) as ex:
        emit("### Target cell: circle crossing, humans invisible, 5 humans "
             f"(held-out seeds {target.start}-{target.stop - 1})\n")
        emit(HEADER)
        policies = {**POLICIES, "AAHP default weights, world": ("aahp", "world")}
        for name, (planner, sensing) in policies.items():
            if only is not None and name not in only:
                continue
            res = list(ex.map(_episode, [("circle", s, 5, False, planner, sensing, extra) for s in target], chunksize=8))
            emit(f"| {name} | {len(res)} | {_cells(res)} |")
        for kind in () if args.target_only else ("circle", "square"):
            for visible in (False, True):
                for n in (5, 10, 20):
                    if (kind, visible, n) == ("circle", False, 5):
                        continue
                    seen = "visible" if visible else "invisible"
                    emit(f"\n### {kind} crossing, humans {seen}, {n} humans "
                         f"(held-out seeds {secondary.start}-{secondary.stop - 1})\n")
                    emit(HEADER)
                    for name, (planner, sensing) in POLICIES.items():
                        if only is not None and name not in only:
                            continue
                        res = list(ex.map(_episode, [(kind, s, n, visible, planner, sensing, extra) for s in secondary], chunksize=8))
                        emit(f"| {name} | {len(res)} | {_cells(res)} |")
    emit(f"\n({time.time() - t0:.0f} s wall clock, {args.workers} worker processes)")
    if args.out:
        with open(args.out, "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
