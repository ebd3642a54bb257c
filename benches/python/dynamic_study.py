"""Dynamic-world study (issue 10): does AAHP's adaptive stage help among walkers and unknown boxes?

One command runs everything and writes ``docs/dynamic.md``:

1. **Outcomes.** Seeded dynamic worlds of four groups (``dynamic(seed, density)`` rooms at low,
   medium and high density, and ``corridor_crossing(seed)`` corridors), for AAHP with scan and
   world sensing, AAHP with ``predict="none"`` (purely reactive) and with ``replan="blocked"``, the
   two ablations (``ahp-astar``: one fixed weight vector on the same A* target; ``pure-pursuit``),
   DWA, APF with A*, AHP with W_obj1 to the goal, and the option of section 3 (``CrowdAAHP``).
   Success, collision rate (Wilson 95% intervals), median time to goal, path length (reached
   episodes) and minimum clearance (every episode: 0 at a contact), with seeded percentile
   bootstrap 95% intervals (``scipy.stats.bootstrap``), per group. Episodes run with
   :func:`aahp.sweep` on local processes.
2. **Where the adaptive weight sets change decisions.** AAHP (the paper's reduced set) drives; at
   every one of its poses the same inputs (pose, scene or scan, predicted movers) also go to
   shadow planners: AAHP with the full 637-vector set, AHP with one weight vector (W_obj1, W_obj2,
   W_obj3) on the same A* target and candidates (the fixed-weight ablation), and the option. The
   fixed-weight choice is also recomputed in NumPy from AAHP's recorded objectives with
   :func:`aahp.ahp.candidate_weights` and :func:`aahp.ahp.select` (a cross-check of the shadow).
   Rates of differing decisions per step, with a bootstrap interval over episodes (steps of one
   episode are not independent), in the dynamic worlds and in the same worlds with the movers and
   unknown boxes removed (static), for scan and world sensing.
3. **The option** (``CrowdAAHP``, beside the paper's method, never in its place): the global stage's
   weights follow the sensed crowding of things the map does not know; see ``docs/dynamic.md``.

Usage::

    python benches/python/dynamic_study.py --worlds 100 --out docs/dynamic.md

Deterministic for a given ``--seed`` and ``--worlds`` (wall-clock figures aside).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses
import math
import os
import platform
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

import aahp
from aahp import ahp as ahp_layer
from aahp.claims import wilson
from aahp.dynamic_worlds import corridor_crossing, dynamic
from aahp.planners import AAHP, AHP, W_OBJ1, W_OBJ2, W_OBJ3, Costs, Planner
from aahp.scenario import Scenario
from aahp.sweep import local_executor, scenario_key, sweep

try:
    from scipy.stats import bootstrap
except ImportError:  # pragma: no cover
    raise SystemExit("dynamic_study needs scipy (the bootstrap intervals): pip install scipy") from None

#: The world groups: three densities of the random room and the corridor with crossing walkers.
GROUPS = ("low", "medium", "high", "corridor")


def make_world(group: str, seed: int) -> Scenario:
    """One world of a group (scan sensing, the small robot of ``aahp.dynamic_worlds``)."""
    if group == "corridor":
        return corridor_crossing(seed, sensing="scan")
    return dynamic(seed, group, sensing="scan")


#: Variants of a world: how the robot senses, predicts and replans, or the world without its
#: movers and unknown boxes (``static``: the map is the whole truth).
VARIANTS: dict[str, Callable[[Scenario], Scenario]] = {
    "scan": lambda sc: dataclasses.replace(sc, sensing="scan"),
    "world": lambda sc: dataclasses.replace(sc, sensing="world"),
    "reactive": lambda sc: dataclasses.replace(sc, sensing="scan", predict="none"),
    "replan": lambda sc: dataclasses.replace(sc, sensing="scan", replan="blocked"),
    "static-scan": lambda sc: dataclasses.replace(sc, sensing="scan", movers=(), unknown=()),
    "static-world": lambda sc: dataclasses.replace(sc, sensing="world", movers=(), unknown=()),
}


# ---- the option: global-stage weights that follow the sensed crowding ----------------------------


def unmapped_crowding(sc: Scenario, pose: tuple[float, float, float], ranges: np.ndarray, fov: float) -> float:
    """How much of the robot's sensing disc is taken by things the map does not know.

    The complement of eq. 18's free-area ratio over the lidar scan, counting only the hits the map
    does not explain (farther than the scan tracker's tolerance from every mapped obstacle;
    mapped hits count as free): ``1 - mean(r_i**2) / R**2``. 0 with nothing unmapped in view;
    a walker 1 m away fills about 0.1 of a 3.5 m disc.
    """
    R = sc.sensor_range
    n = len(ranges)
    r = np.minimum(np.asarray(ranges, dtype=float), R)
    hit = np.flatnonzero(r < R * (1 - 1e-9))
    if not hit.size:
        return 0.0
    ang = pose[2] + (np.linspace(-0.5 * fov, 0.5 * fov, n) if n > 1 else np.zeros(1))
    pts = np.column_stack([pose[0] + r[hit] * np.cos(ang[hit]), pose[1] + r[hit] * np.sin(ang[hit])])
    tol = max(0.75 * sc.astar_resolution, 2 * sc.margin, 1e-6)
    mapped = np.atleast_1d(sc.world.clearance(pts)) <= tol
    free = r.copy()
    free[hit[mapped]] = R
    return float(1.0 - np.mean((free / R) ** 2))


def _weights(values: np.ndarray, costs: tuple[float, float, float, bool], relative_safety: bool) -> np.ndarray:
    """Eq. 7's candidate-weight matrix of ``(distance, rotation, safety)`` values, in the core's
    cost forms (costs shifted by their minimum when ``relative``; the safety benefit shifted by its
    worst value only with ``relative_safety``: the core never shifts it)."""
    d_off, r_off, s_off, rel = costs
    return np.column_stack(
        [
            ahp_layer.candidate_weights(values[:, 0], benefit=False, offset=d_off, relative=rel),
            ahp_layer.candidate_weights(values[:, 1], benefit=False, offset=r_off, relative=rel),
            ahp_layer.candidate_weights(values[:, 2], benefit=True, offset=s_off, relative=relative_safety),
        ]
    )


@dataclass
class CrowdAAHP(AAHP):
    """AAHP whose global stage (eqs. 16-18) leans to safety where unmapped things crowd the robot.

    The paper's local stage and global objectives are unchanged. Only the final choice among the
    local winners differs: with ``lam = min(1, crowding / saturation)`` (``unmapped_crowding`` of
    the robot's own lidar scan), the score of winner ``k`` is
    ``(1 - lam) * score_paper(k) + lam * score_crowd(k)``, where ``score_paper`` is the paper's
    (``global_weights`` over the core's cost forms) and ``score_crowd`` uses ``crowd_weights``
    with the scan-safety benefit shifted by the worst winner's (offset ``safety_offset``), so that
    differences in safety weigh like differences in distance. With nothing unmapped in view it is
    exactly the paper's AAHP (checked: the recomputed paper choice equals the core's at every step).

    Pure Python around the core (a planner subclass of this study); the core change it would need
    is described in ``docs/dynamic.md``.
    """

    crowd_weights: tuple[float, float, float] = W_OBJ1
    saturation: float = 0.1
    safety_offset: float = 0.05
    name: str = "AAHP + crowd weights"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (math.isfinite(self.saturation) and self.saturation > 0 and math.isfinite(self.safety_offset) and self.safety_offset >= 0):
            raise aahp.InvalidValueError(f"saturation must be > 0 and safety_offset >= 0, got {self.saturation}, {self.safety_offset}")
        w = tuple(float(x) for x in self.crowd_weights)
        if len(w) != 3 or min(w) < 0 or sum(w) <= 0:
            raise aahp.InvalidValueError(f"crowd_weights must be 3 numbers >= 0, not all 0, got {self.crowd_weights!r}")
        self.crowd_weights = (w[0], w[1], w[2])

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> Any:
        return _CrowdCore(super().build(scenario, reference), self, scenario)


class _CrowdCore:
    """The decision core of :class:`CrowdAAHP`: the paper's core, then the re-weighted choice."""

    def __init__(self, inner: Any, p: CrowdAAHP, sc: Scenario) -> None:
        self.inner, self.p, self.sc = inner, p, sc
        self.fov = sc.lidar[0]
        self.rays = sc.lidar[1]
        self.paper = tuple(float(x) for x in p.global_weights)
        self.costs = p.global_costs._tuple()
        self.crowd_costs = (self.costs[0], self.costs[1], float(p.safety_offset), self.costs[3])
        self.mismatches = 0  # steps where the recomputed paper choice differed from the core's
        self.changed = 0
        self.last_lam = 0.0

    def step(self, x: float, y: float, th: float, scene: Any = None, movers: Any = None, horizon: Any = (0.0, 0.0)) -> Any:
        out = self.inner.step(x, y, th, scene, movers, horizon)
        sensor = scene if scene is not None else self.sc.world
        ranges = sensor.scan((x, y, th), self.fov, self.rays, self.sc.sensor_range)
        return self._reweigh((x, y, th), ranges, out)

    def step_scan(self, x: float, y: float, th: float, ranges: Any, angle_min: float, inc: float, *rest: Any) -> Any:
        out = self.inner.step_scan(x, y, th, ranges, angle_min, inc, *rest)
        return self._reweigh((x, y, th), ranges, out)

    def step_recovery(self, *a: Any, **k: Any) -> Any:
        return self.inner.step_recovery(*a, **k)

    def set_reference(self, path: Any) -> None:
        self.inner.set_reference(path)

    def last_decision(self) -> Any:
        return self.inner.last_decision()

    def _reweigh(self, pose: tuple[float, float, float], ranges: np.ndarray, out: Any) -> Any:
        status, nx, ny, nth, safety, choice = out
        self.last_lam = 0.0
        if status != "moved" or choice < 0:
            return out
        pts, _feas, _objs, winners, _ref, glob = self.inner.last_decision()
        if len(winners) < 2:
            return out
        glob = np.asarray(glob, dtype=float)
        w_paper = _weights(glob, self.costs, False)
        s_paper = w_paper @ np.asarray(self.paper)
        if int(winners[int(np.argmax(s_paper))]) != int(choice):
            self.mismatches += 1
        lam = min(1.0, unmapped_crowding(self.sc, pose, ranges, self.fov) / self.p.saturation)
        self.last_lam = lam
        if lam <= 0.0:
            return out
        s_crowd = _weights(glob, self.crowd_costs, True) @ np.asarray(self.p.crowd_weights)
        k = int(winners[int(np.argmax((1 - lam) * s_paper + lam * s_crowd))])
        if k == int(choice):
            return out
        self.changed += 1
        px, py = float(pts[k, 0]), float(pts[k, 1])
        return ("moved", px, py, math.atan2(py - pose[1], px - pose[0]), safety, k)


# ---- shadows: other planners' choices at AAHP's poses --------------------------------------------------


@dataclass
class Shadowed(Planner):
    """Drives with ``primary``; every forward decision's inputs also go to ``shadows`` (whose choices
    are logged, never executed). All are built on the same scenario and reference path."""

    primary: Planner = field(default_factory=AAHP)
    shadows: tuple[Planner, ...] = ()
    name: str = "shadowed"

    @property
    def uses_astar(self) -> bool:  # type: ignore[override]
        return self.primary.uses_astar

    def reference_path(self, scenario: Scenario) -> np.ndarray | None:
        return self.primary.reference_path(scenario)

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> Any:
        self.core = _ShadowCore(scenario, self.primary.build(scenario, reference), [s.build(scenario, reference) for s in self.shadows])
        return self.core


class _ShadowCore:
    def __init__(self, sc: Scenario, primary: Any, shadows: list[Any]) -> None:
        self.sc, self.primary, self.shadows = sc, primary, shadows
        self.fov = sc.lidar[0]
        self.rays = sc.lidar[1]
        self.rows: list[list[float]] = []

    def step(self, x: float, y: float, th: float, scene: Any = None, movers: Any = None, horizon: Any = (0.0, 0.0)) -> Any:
        out = self.primary.step(x, y, th, scene, movers, horizon)
        shadow = [s.step(x, y, th, scene, movers, horizon) for s in self.shadows]
        sensor = scene if scene is not None else self.sc.world
        ranges = sensor.scan((x, y, th), self.fov, self.rays, self.sc.sensor_range)
        self._log((x, y, th), ranges, out, shadow)
        return out

    def step_scan(self, x: float, y: float, th: float, ranges: Any, *rest: Any) -> Any:
        out = self.primary.step_scan(x, y, th, ranges, *rest)
        shadow = [s.step_scan(x, y, th, ranges, *rest) for s in self.shadows]
        self._log((x, y, th), ranges, out, shadow)
        return out

    def step_recovery(self, *a: Any, **k: Any) -> Any:
        for s in self.shadows:
            s.step_recovery(*a, **k)  # keeps the shadows' state in step with the primary's
        return self.primary.step_recovery(*a, **k)

    def set_reference(self, path: Any) -> None:
        self.primary.set_reference(path)
        for s in self.shadows:
            s.set_reference(path)

    def last_decision(self) -> Any:
        return self.primary.last_decision()

    def _log(self, pose: tuple[float, float, float], ranges: np.ndarray, out: Any, shadow: list[Any]) -> None:
        if out[0] != "moved" or out[5] < 0:
            return
        pts, feas, objs, winners, _ref, _glob = self.primary.last_decision()
        # The fixed-weight choices recomputed from AAHP's own record (eqs. 4-8, the core's local
        # cost form: aahp.Costs(), the safety benefit unshifted).
        f = np.flatnonzero(feas)
        w_cand = _weights(np.asarray(objs, dtype=float)[f], Costs()._tuple(), False)
        recomputed = [int(f[ahp_layer.select(w_cand, w)]) for w in (W_OBJ1, W_OBJ2, W_OBJ3)]
        crowd = unmapped_crowding(self.sc, pose, ranges, self.fov)
        self.rows.append([float(out[5]), *(float(s[5]) for s in shadow), *recomputed, len(winners), len(f), crowd])


#: The shadows of the decision analysis, in column order after AAHP's own choice.
SHADOWS = ("full", "W_obj1", "W_obj2", "W_obj3", "option")
ROW = ("aahp", *SHADOWS, "py_W_obj1", "py_W_obj2", "py_W_obj3", "winners", "feasible", "crowding")


def _shadowed() -> Shadowed:
    return Shadowed(
        AAHP(),
        (
            AAHP(weight_set="full"),
            AHP(weights=W_OBJ1, use_astar=True),
            AHP(weights=W_OBJ2, use_astar=True),
            AHP(weights=W_OBJ3, use_astar=True),
            CrowdAAHP(),
        ),
    )


def decision_episode(job: tuple[str, int, str]) -> dict[str, Any]:
    """One AAHP episode with its shadows: the per-step rows (``ROW`` columns)."""
    group, seed, variant = job
    sc = VARIANTS[variant](make_world(group, seed))
    p = _shadowed()
    res = aahp.simulate(sc, p)
    rows = np.asarray(p.core.rows, dtype=float).reshape(-1, len(ROW))
    option = p.core.shadows[-1]
    return {"group": group, "seed": seed, "variant": variant, "outcome": res.outcome, "rows": rows, "option_mismatches": option.mismatches}


# ---- statistics ---------------------------------------------------------------------------------------


def rate(flags: Sequence[bool]) -> tuple[float, float, float, int]:
    """Share of True with its Wilson 95% interval, and n."""
    v = [bool(x) for x in flags]
    k, n = sum(v), len(v)
    lo, hi = wilson(k, n)
    return (k / n if n else math.nan, lo, hi, n)


def median_ci(x: Sequence[float], seed: int) -> tuple[float, float, float, int]:
    """Median with a seeded percentile-bootstrap 95% interval (2000 resamples), and n."""
    a = np.asarray([v for v in x if math.isfinite(v)], dtype=float)
    if a.size == 0:
        return (math.nan, math.nan, math.nan, 0)
    if a.size < 3 or np.all(a == a[0]):
        return (float(np.median(a)), float(np.median(a)), float(np.median(a)), int(a.size))
    ci = bootstrap((a,), np.median, n_resamples=2000, method="percentile", random_state=np.random.default_rng(seed)).confidence_interval
    return (float(np.median(a)), float(ci.low), float(ci.high), int(a.size))


def ratio_ci(num: np.ndarray, den: np.ndarray, seed: int) -> tuple[float, float, float]:
    """``sum(num) / sum(den)`` with a seeded cluster bootstrap over episodes (percentile, 2000)."""
    num, den = np.asarray(num, dtype=float), np.asarray(den, dtype=float)
    if den.sum() <= 0:
        return (math.nan, math.nan, math.nan)
    est = float(num.sum() / den.sum())
    if len(num) < 3 or np.all(num == num[0]) and np.all(den == den[0]):
        return (est, est, est)

    def stat(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
        s = b.sum(axis=axis)
        return np.where(s > 0, a.sum(axis=axis) / np.where(s > 0, s, 1), 0.0)

    ci = bootstrap((num, den), stat, paired=True, vectorized=True, n_resamples=2000, method="percentile",
                   random_state=np.random.default_rng(seed)).confidence_interval
    return (est, float(ci.low), float(ci.high))


def paired_diff(a: np.ndarray, b: np.ndarray, seed: int) -> tuple[float, float, float]:
    """Mean of ``a - b`` (paired flags per world) with a seeded percentile-bootstrap interval."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    if len(d) < 3 or np.all(d == d[0]):
        return (float(d.mean()) if len(d) else math.nan,) * 3  # type: ignore[return-value]
    ci = bootstrap((d,), np.mean, n_resamples=2000, method="percentile", random_state=np.random.default_rng(seed)).confidence_interval
    return (float(d.mean()), float(ci.low), float(ci.high))


def _pct(r: tuple[float, ...]) -> str:
    return "-" if not r[-1] or math.isnan(r[0]) else f"{100 * r[0]:.1f} ({100 * r[1]:.1f}-{100 * r[2]:.1f})"


def _med(r: tuple[float, ...], digits: int = 1) -> str:
    return "-" if not r[3] else f"{r[0]:.{digits}f} ({r[1]:.{digits}f}-{r[2]:.{digits}f})"


def _pp(r: tuple[float, ...]) -> str:
    return "-" if math.isnan(r[0]) else f"{100 * r[0]:+.1f} ({100 * r[1]:+.1f} to {100 * r[2]:+.1f})"


# ---- 1. outcomes -------------------------------------------------------------------------------------


#: The planners of the outcome study: (label, planner, variant of the world).
def configs() -> list[tuple[str, Any, str]]:
    return [
        ("AAHP (scan)", "aahp", "scan"),
        ("AAHP (world)", "aahp", "world"),
        ("AAHP, predict=none (scan)", "aahp", "reactive"),
        ("AAHP, replan=blocked (scan)", "aahp", "replan"),
        ("AHP W_obj1 on A* (ablation, scan)", "ahp-astar", "scan"),
        ("Pure pursuit (ablation, scan)", "pure-pursuit", "scan"),
        ("DWA (scan)", "dwa", "scan"),
        ("APF with A* (scan)", "apf-astar", "scan"),
        ("AHP W_obj1 (scan)", "ahp", "scan"),
        ("AHP W_obj1 on A* (ablation, world)", "ahp-astar", "world"),
        ("Pure pursuit (ablation, world)", "pure-pursuit", "world"),
        ("DWA (world)", "dwa", "world"),
        ("APF with A* (world)", "apf-astar", "world"),
        ("AHP W_obj1 (world)", "ahp", "world"),
        ("option: AAHP + crowd weights (scan)", CrowdAAHP(), "scan"),
        ("option: AAHP + crowd weights (world)", CrowdAAHP(), "world"),
    ]


def run_outcomes(worlds: list[tuple[str, int, Scenario]], executor: cf.Executor, runs: str | None) -> Any:
    import pandas as pd

    frames = []
    cfgs = configs()
    for variant in dict.fromkeys(v for _, _, v in cfgs):
        planners = [(label, p) for label, p, v in cfgs if v == variant]
        scs = [VARIANTS[variant](sc) for _, _, sc in worlds]
        where = {scenario_key(sc): (g, s) for (g, s, _), sc in zip(worlds, scs)}
        t0 = time.perf_counter()
        print(f"dynamic_study: outcomes, variant {variant!r}: {len(scs)} worlds x {len(planners)} planners", file=sys.stderr, flush=True)
        out = None if runs is None else os.path.join(runs, f"{variant}.parquet")
        df = sweep(scs, planners, executor=executor, progress=True, out=out)
        df["group"] = df["scenario_key"].map(lambda k: where[k][0])
        df["world_seed"] = df["scenario_key"].map(lambda k: where[k][1])
        df["variant"] = variant
        frames.append(df[["group", "world_seed", "variant", "planner", "outcome", "reason", "success", "collisions", "time", "distance", "min_clearance", "steps", "replans"]])
        print(f"dynamic_study:   {len(df)} episodes in {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
    return pd.concat(frames, ignore_index=True)


def outcome_tables(df: Any, seed: int) -> list[str]:
    labels = [c[0] for c in configs()]
    out: list[str] = []
    for group in [*GROUPS, "all"]:
        g = df if group == "all" else df[df["group"] == group]
        n_worlds = g["world_seed"].nunique() if group != "all" else len(g.drop_duplicates(["group", "world_seed"]))
        title = {"low": "Rooms, low density (2 walkers, no unknown box)", "medium": "Rooms, medium density (5 walkers, 2 unknown boxes)",
                 "high": "Rooms, high density (10 walkers, 3 unknown boxes)", "corridor": "Corridors (4-8 crossing walkers, 2 unknown boxes)",
                 "all": "All groups pooled"}[group]
        out += [f"### {title}: {n_worlds} worlds", "",
                "| planner | success % | collision % | time to goal, s | length, m | min clearance, m | stuck / loop / max_steps |",
                "|---|---|---|---|---|---|---|"]
        for i, label in enumerate(labels):
            e = g[g["planner"] == label]
            ok = e[e["outcome"] == "reached"]
            k = seed + 1000 * i + 17 * GROUPS.index(group) if group in GROUPS else seed + 1000 * i + 99
            other = "/".join(str(int((e["outcome"] == o).sum())) for o in ("stuck", "loop", "max_steps"))
            out.append(
                f"| {label} | {_pct(rate(e['success']))} | {_pct(rate(e['collisions'] > 0))} | "
                f"{_med(median_ci(ok['time'], k + 1))} | {_med(median_ci(ok['distance'], k + 2))} | "
                f"{_med(median_ci(e['min_clearance'], k + 3), 3)} | {other} |"
            )
        out.append("")
    return out


def paired_table(df: Any, seed: int) -> list[str]:
    """Paired differences on the same worlds: AAHP (scan) minus each other planner."""
    base = "AAHP (scan)"
    others = ["AHP W_obj1 on A* (ablation, scan)", "Pure pursuit (ablation, scan)", "AAHP, predict=none (scan)",
              "AAHP, replan=blocked (scan)", "AAHP (world)", "option: AAHP + crowd weights (scan)"]
    out = ["| AAHP (scan) minus | " + " | ".join(GROUPS) + " |", "|---|" + "---|" * len(GROUPS)]
    for metric, f in (("success", lambda e: e["success"].to_numpy(dtype=float)), ("collision", lambda e: (e["collisions"] > 0).to_numpy(dtype=float))):
        for j, o in enumerate(others):
            cells = []
            for gi, group in enumerate(GROUPS):
                g = df[df["group"] == group]
                a = g[g["planner"] == base].set_index("world_seed").sort_index()
                b = g[g["planner"] == o].set_index("world_seed").sort_index()
                common = a.index.intersection(b.index)
                cells.append(_pp(paired_diff(f(a.loc[common]), f(b.loc[common]), seed + 31 * j + 7 * gi + (0 if metric == "success" else 500))))
            out.append(f"| {o}: {metric} (points) | " + " | ".join(cells) + " |")
    return out


# ---- 2. decisions ---------------------------------------------------------------------------------------


def run_decisions(worlds: list[tuple[str, int, Scenario]], variants: Sequence[str], executor: cf.Executor) -> list[dict[str, Any]]:
    # Without movers and boxes the rooms of one seed are the same at every density (the generator
    # draws the room first): the static variants run once per room, under the group "rooms".
    jobs = [(g, s, v) for v in variants for g, s, _ in worlds
            if not v.startswith("static") or g in ("low", "corridor") or ("low" not in {w[0] for w in worlds} and g == "medium")]
    t0 = time.perf_counter()
    out = []
    print(f"dynamic_study: decisions, {len(jobs)} AAHP episodes with {len(SHADOWS)} shadows", file=sys.stderr, flush=True)
    for i, r in enumerate(executor.map(decision_episode, jobs, chunksize=8)):
        if r["variant"].startswith("static") and r["group"] != "corridor":
            r["group"] = "rooms"
        out.append(r)
        if (i + 1) % 200 == 0 or i + 1 == len(jobs):
            print(f"dynamic_study:   {i + 1}/{len(jobs)} episodes, {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
    return out


def decision_tables(eps: list[dict[str, Any]], seed: int) -> tuple[list[str], dict[str, Any]]:
    col = {c: i for i, c in enumerate(ROW)}
    facts: dict[str, Any] = {"steps": 0, "py_mismatch": 0, "option_mismatch": sum(e["option_mismatches"] for e in eps)}
    for e in eps:
        r = e["rows"]
        facts["steps"] += len(r)
        for w in ("W_obj1", "W_obj2", "W_obj3"):
            facts["py_mismatch"] += int((r[:, col[w]] != r[:, col[f"py_{w}"]]).sum())
    comparisons = [("full 637 set", "full"), ("W_obj1 (0.2, 0.2, 0.6)", "W_obj1"), ("W_obj2 (0.2, 0.6, 0.2)", "W_obj2"),
                   ("W_obj3 (0.6, 0.2, 0.2)", "W_obj3"), ("option (crowd weights)", "option")]
    variants = list(dict.fromkeys(e["variant"] for e in eps))
    out = ["| world | sensing | steps | global stage ran % | AAHP vs " + " | AAHP vs ".join(c[0] for c in comparisons) + " |",
           "|---|---|---|---|" + "---|" * len(comparisons)]
    for v in variants:
        shown = ["rooms", "corridor"] if v.startswith("static") else list(GROUPS)
        for gi, group in enumerate([*shown, "all"]):
            sel = [e for e in eps if e["variant"] == v and (group == "all" or e["group"] == group)]
            if not sel:
                continue
            steps = np.array([len(e["rows"]) for e in sel], dtype=float)
            ran = np.array([(e["rows"][:, col["winners"]] > 1).sum() for e in sel], dtype=float)
            cells = [_pct((*ratio_ci(ran, steps, seed + gi), 1))]
            for ci, (_, c) in enumerate(comparisons):
                diff = np.array([(e["rows"][:, col[c]] != e["rows"][:, col["aahp"]]).sum() for e in sel], dtype=float)
                cells.append(_pct((*ratio_ci(diff, steps, seed + 100 * ci + gi), 1)))
            world = ("static " if v.startswith("static") else "dynamic ") + group
            out.append(f"| {world} | {v.split('-')[-1]} | {int(steps.sum())} | " + " | ".join(cells) + " |")
    # Where the differences are: dynamic worlds, by what is in view.
    out += ["", "Dynamic worlds only, by whether something the map does not know is in the robot's lidar view "
            "(crowding > 0, see 'The option') and by the number of distinct local winners:", "",
            "| sensing | steps in this class | share of steps | AAHP vs W_obj1 | AAHP vs W_obj3 | AAHP vs full | AAHP vs option |", "|---|---|---|---|---|---|---|"]
    for v in [x for x in variants if not x.startswith("static")]:
        sel = [e for e in eps if e["variant"] == v]
        total = sum(len(e["rows"]) for e in sel)
        classes: list[tuple[str, Callable[[np.ndarray], np.ndarray]]] = [
            ("nothing unmapped in view", lambda r: r[:, col["crowding"]] == 0),
            ("unmapped obstacle in view", lambda r: r[:, col["crowding"]] > 0),
            ("1 local winner", lambda r: r[:, col["winners"]] == 1),
            ("2 local winners", lambda r: r[:, col["winners"]] == 2),
            ("3+ local winners", lambda r: r[:, col["winners"]] >= 3),
        ]
        for ki, (name, f) in enumerate(classes):
            steps = np.array([f(e["rows"]).sum() for e in sel], dtype=float)
            cells = []
            for ci, c in enumerate(("W_obj1", "W_obj3", "full", "option")):
                diff = np.array([(f(e["rows"]) & (e["rows"][:, col[c]] != e["rows"][:, col["aahp"]])).sum() for e in sel], dtype=float)
                cells.append(_pct((*ratio_ci(diff, steps, seed + 7 * ki + 1000 * ci), 1)))
            out.append(f"| {v} | {name}: {int(steps.sum())} | {100 * steps.sum() / max(total, 1):.1f}% | " + " | ".join(cells) + " |")
    allrows = np.vstack([e["rows"] for e in eps if not e["variant"].startswith("static")] or [np.zeros((0, len(ROW)))])
    facts["winners_hist"] = {int(k): int(v) for k, v in zip(*np.unique(allrows[:, col["winners"]], return_counts=True))}
    return out, facts


# ---- 3. the option's parameters, on development seeds ---------------------------------------------------


def tune_table(n: int, executor: cf.Executor) -> list[str]:
    """The option's parameter grid on development worlds (seeds 0..n-1 of the high-density rooms and
    the corridors, scan sensing), apart from the study's seeds: was there a setting worth choosing?"""
    worlds = [(g, s, make_world(g, s)) for g in ("high", "corridor") for s in range(n)]
    planners: list[tuple[str, Any]] = [("paper AAHP", AAHP())]
    for sat in (0.05, 0.1, 0.2):
        for off in (0.02, 0.05, 0.2):
            planners.append((f"saturation {sat}, safety offset {off}", CrowdAAHP(saturation=sat, safety_offset=off)))
    planners.append(("crowd weights (0.1, 0.1, 0.8)", CrowdAAHP(crowd_weights=(0.1, 0.1, 0.8))))
    print(f"dynamic_study: option grid on {len(worlds)} development worlds x {len(planners)} planners", file=sys.stderr, flush=True)
    scs = [sc for _, _, sc in worlds]
    group = {scenario_key(sc): g for g, _, sc in worlds}
    df = sweep(scs, planners, executor=executor, progress=True)
    df["group"] = df["scenario_key"].map(group)
    out = ["| option setting | high: success % | high: collision % | corridor: success % | corridor: collision % |", "|---|---|---|---|---|"]
    for label, _ in planners:
        cells = []
        for g in ("high", "corridor"):
            e = df[(df["planner"] == label) & (df["group"] == g)]
            cells += [_pct(rate(e["success"])), _pct(rate(e["collisions"] > 0))]
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    return out


# ---- figures ------------------------------------------------------------------------------------------


def images(directory: str) -> list[str]:
    """``dynamic_corridor.png`` (AAHP, scan sensing, corridor seed 0) and ``dynamic_factory.png``
    (AAHP in ``factory_workers(0)``, world sensing as the paper) with ``plot_dynamic_run``."""
    import matplotlib

    matplotlib.use("Agg")
    from aahp.dynamic_worlds import factory_workers
    from aahp.plotting import plot_dynamic_run

    out = []
    for name, sc, snaps in (("dynamic_corridor.png", corridor_crossing(0), 7), ("dynamic_factory.png", factory_workers(0), 6)):
        res = aahp.simulate(sc, "aahp")
        fig = plot_dynamic_run(sc, res, snapshots=snaps)
        if name == "dynamic_corridor.png":
            fig.set_size_inches(15, 4.2)
        path = os.path.join(directory, name)
        fig.savefig(path, dpi=110, bbox_inches="tight")
        out.append(f"{path}: {res.outcome}, {res.steps} steps, {res.time:.1f} s, min clearance {res.min_clearance:.3f} m")
    return out


# ---- the report ---------------------------------------------------------------------------------------

BEGIN, END = "<!-- dynamic_study: begin -->", "<!-- dynamic_study: end -->"


def _commit() -> str:
    """The repository's commit (with "+changes" when the work tree differs), or "unknown"."""
    import subprocess

    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+changes" if dirty else "")


def write_results(path: str, text: str) -> None:
    """Put ``text`` between the markers of ``path`` (the prose around them stays), or write the
    file with the markers when it has none."""
    p = Path(path)
    old = p.read_text() if p.exists() else ""
    if BEGIN in old and END in old:
        head, rest = old.split(BEGIN, 1)
        tail = rest.split(END, 1)[1]
        p.write_text(f"{head}{BEGIN}\n{text}{END}{tail}")
    else:
        p.write_text(f"{old}{BEGIN}\n{text}{END}\n")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", type=int, default=100, help="worlds per group (default: %(default)s)")
    p.add_argument("--seed", type=int, default=10000, help="first world seed, the same in every group (default: %(default)s)")
    p.add_argument("--groups", default=",".join(GROUPS), help="comma-separated groups (default: %(default)s)")
    p.add_argument("--runs", default=None, help="sweep directory for the outcome rows (resumable; default: none)")
    p.add_argument("--out", default=None, help="write the Markdown results here (default: stdout)")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: one per core)")
    p.add_argument("--skip-decisions", action="store_true", help="outcomes only")
    p.add_argument("--images", default=None, metavar="DIR", help="only draw docs/img/dynamic_*.png into DIR and stop")
    p.add_argument("--tune", type=int, default=60, help="development worlds per group for the option's grid, 0: skip (default: %(default)s)")
    a = p.parse_args(argv)
    if a.images:
        for line in images(a.images):
            print(line)
        return 0
    groups = [g for g in a.groups.split(",") if g]
    for g in groups:
        if g not in GROUPS:
            p.error(f"unknown group {g!r}; known: {', '.join(GROUPS)}")
    t0 = time.perf_counter()
    worlds = [(g, s, make_world(g, s)) for g in groups for s in range(a.seed, a.seed + a.worlds)]
    print(f"dynamic_study: {len(worlds)} worlds in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    ex = local_executor(a.workers)
    try:
        df = run_outcomes(worlds, ex, a.runs)
        t1 = time.perf_counter()
        eps = [] if a.skip_decisions else run_decisions(worlds, ["scan", "world", "static-scan", "static-world"], ex)
        t_dec = time.perf_counter() - t1
        tune = tune_table(a.tune, ex) if a.tune > 0 else []
    finally:
        ex.shutdown()
    secs = time.perf_counter() - t0
    command = "python benches/python/dynamic_study.py " + shlex.join(argv if argv is not None else sys.argv[1:])
    lines = [f"Command: `{command.strip()}` ({secs:.0f} s on this machine: {os.cpu_count()} cores, Python "
             f"{platform.python_version()}, {time.strftime('%Y-%m-%d')}, code at {_commit()}; {len(df)} outcome episodes, "
             f"{len(eps)} shadowed AAHP episodes in {t_dec:.0f} s).", "", "## Results: outcomes", ""]
    lines += outcome_tables(df, a.seed)
    lines += ["### Paired differences on the same worlds (percentage points, bootstrap 95% interval over worlds)", ""]
    lines += paired_table(df, a.seed)
    reasons = df[(df["planner"] == "AAHP (scan)") & ~df["success"]]["reason"].str.replace(r" at .*| \(.*", "", regex=True)
    lines += ["", "Why AAHP (scan) failed, all groups: " + ", ".join(f"{k} ({v})" for k, v in reasons.value_counts().items()) + "."]
    if eps:
        tab, facts = decision_tables(eps, a.seed)
        lines += ["", "## Results: decisions", "", *tab, "",
                  f"Cross-checks: the NumPy recomputation of the W_obj1-3 choices from AAHP's recorded objectives differed from "
                  f"the shadow cores' in {facts['py_mismatch']} of {3 * facts['steps']} step comparisons; the option's recomputation "
                  f"of the paper's global stage differed from the core's choice in {facts['option_mismatch']} steps. Distinct local "
                  f"winners per step (dynamic worlds): {facts['winners_hist']}."]
    if tune:
        lines += ["", f"## Results: the option's parameter grid (development seeds 0-{a.tune - 1}, scan sensing)", "", *tune]
    text = "\n".join(lines) + "\n"
    if a.out:
        write_results(a.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
