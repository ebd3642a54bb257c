"""Real maps at a real robot's scale: the ROS maps and MovingAI maps shipped in ``aahp/data`` with a
0.2-0.3 m robot, a 3.5 m lidar and 0.5 m steps (``aahp.Scenario.for_robot``), in world and scan
sensing. Prints a Markdown table (success, length over the A* grid path, reasons per planner).

Usage::

    python benches/python/real_maps_study.py --maps 60 --workers 2 > /tmp/real.md

Deterministic for a given ``--seed`` (start/goal pairs come from ``aahp.random_scenarios``).
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import math
import statistics
from concurrent.futures import ProcessPoolExecutor

import aahp
from aahp.random_maps import random_scenarios


def run(args: tuple[str, int, str, str]) -> dict[str, object]:
    kind, seed, sensing, planner = args
    sc = random_scenarios(kind, 1, seed)[0]
    sc = dataclasses.replace(sc, sensing=sensing)
    res = aahp.simulate(sc, planner)
    ref = sc.reference_path()
    reached_goal = res.success and math.dist(res.path[-1], sc.goal) == 0.0
    return dict(kind=kind, seed=seed, sensing=sensing, planner=planner, outcome=res.outcome, reason=res.reason,
                on_goal=reached_goal, ratio=res.distance / ref.grid_length if res.success else math.nan,
                collisions=res.collisions, steps=res.steps)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--maps", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--planners", default="aahp,ahp-astar,pure-pursuit,dwa")
    a = ap.parse_args()
    jobs = [(kind, a.seed + i, sensing, p) for kind in ("rosmaps", "movingai") for i in range(a.maps)
            for sensing in ("world", "scan") for p in a.planners.split(",")]
    with ProcessPoolExecutor(a.workers) as ex:
        rows = list(ex.map(run, jobs, chunksize=4))
    groups: dict[tuple[str, str, str], list[dict[str, object]]] = collections.defaultdict(list)
    for r in rows:
        groups[(str(r["kind"]), str(r["sensing"]), str(r["planner"]))].append(r)
    print("| maps | sensing | planner | reached | off the goal | median length / A* | collisions | other outcomes (reasons) |")
    print("|---|---|---|---|---|---|---|---|")
    for (kind, sensing, p), rs in sorted(groups.items()):
        ok = [r for r in rs if r["outcome"] == "reached"]
        off = sum(1 for r in ok if not r["on_goal"])
        ratios = [float(r["ratio"]) for r in ok]  # type: ignore[arg-type]
        med = f"{statistics.median(ratios):.3f}" if ratios else "-"
        other = collections.Counter(str(r["reason"]).split(" at ")[0] for r in rs if r["outcome"] != "reached")
        desc = "; ".join(f"{n}x {k}" for k, n in other.most_common(3)) or "-"
        print(f"| {kind} | {sensing} | {p} | {len(ok)}/{len(rs)} ({100 * len(ok) / len(rs):.0f}%) | {off} | {med} | "
              f"{sum(int(r['collisions']) for r in rs)} | {desc} |")  # type: ignore[call-overload]


if __name__ == "__main__":
    main()
