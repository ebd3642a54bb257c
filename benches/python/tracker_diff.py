"""Differential diagnosis of the scan tracker: the core's (``aahp.tracking.ScanTracker``) against
the numpy tracker it replaced (``python/aahp/tracking.py`` as of commit ``cffad00``, kept here as
the reference ``OldTracker``), fed the same scans (``docs/dynamic.md``, "Static or moving").

Modes:

- ``swap``: closed loop, the current navigator and simulator, but the decisions' moving discs come
  from the reference tracker (``--tracker old``) or the core's (``--tracker core``, the same as
  ``simulate``); prints outcome counts.
- ``diff``: the episode as ``simulate`` runs it (core tracker), and the reference tracker fed the
  same scans beside it; for each collision, the last decisions before it: the walker that was hit
  (truth), the nearest disc of each tracker, and the core track's flags (static / moving).

Usage::

    python benches/python/tracker_diff.py swap rosmap=0:20 [--tracker old] [--params '{}']
    python benches/python/tracker_diff.py diff rosmap=0:20 [--last 6]
"""

from __future__ import annotations

import argparse
import collections
import json
import math
import re
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import aahp
import aahp.sim as sim_module
from aahp.dynamic_worlds import corridor_crossing, rosmap_walkers
from aahp.tracking import ScanTracker, wall_images

WORLDS = {"rosmap": rosmap_walkers, "corridor": corridor_crossing}


# --- the reference: cffad00's numpy tracker -------------------------------------------------


def unexplained_hits(scenario: Any, pose: Any, ranges: np.ndarray, fov: float, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    n = len(ranges)
    idx = np.flatnonzero(ranges < scenario.sensor_range * (1 - 1e-9))
    ang = pose[2] + (np.linspace(-0.5 * fov, 0.5 * fov, n) if n > 1 else np.zeros(1))[idx]
    pts = np.column_stack([pose[0] + ranges[idx] * np.cos(ang), pose[1] + ranges[idx] * np.sin(ang)])
    if len(pts):
        keep = np.atleast_1d(scenario.world.clearance(pts)) > tolerance
        idx, pts = idx[keep], pts[keep]
    return idx, pts


@dataclass
class _Track:
    x: np.ndarray
    P: np.ndarray
    radius: float
    t: float
    seen: float
    hits: int = 1


@dataclass
class OldTracker:
    scenario: Any
    link: float = 0.5
    pad: float = 0.15
    growth: float = 0.4
    max_speed: float = 2.0
    accel: float = 2.0
    noise: float = 0.1
    v0: float = 1.0
    coast: float = 1.0
    gate: float = 0.6
    maneuver: float = 9.21
    settle: float = 1.0
    cell: float = 0.1
    _tracks: list[_Track] = field(default_factory=list)
    _cells: dict[tuple[int, int], tuple[float, float]] = field(default_factory=dict)

    def _clusters(self, pose: Any, ranges: np.ndarray, fov: float, t: float) -> list[tuple[np.ndarray, float]]:
        sc = self.scenario
        n = len(ranges)
        idx, pts = unexplained_hits(sc, pose, ranges, fov, max(0.75 * sc.astar_grid[0], 2 * sc.margin, 1e-6))
        if self.settle > 0 and len(pts):
            keep = np.ones(len(pts), bool)
            cells = self._cells
            for k, (px, py) in enumerate(pts):
                key = (int(math.floor(px / self.cell)), int(math.floor(py / self.cell)))
                first, last = cells.get(key, (t, t))
                if t - last > 0.35:
                    first = t
                cells[key] = (first, t)
                keep[k] = t - first < self.settle
            if len(cells) > 20000:
                self._cells = {k: v for k, v in cells.items() if t - v[1] <= 1.0}
            idx, pts = idx[keep], pts[keep]
        clusters: list[np.ndarray] = []
        start = 0
        for k in range(1, len(idx) + 1):
            if k == len(idx) or idx[k] != idx[k - 1] + 1 or math.dist(pts[k], pts[k - 1]) > self.link:
                clusters.append(pts[start:k])
                start = k
        if len(idx) and fov >= 2 * math.pi - 1e-9 and len(clusters) > 1:
            if idx[0] == 0 and idx[-1] == n - 1 and math.dist(pts[0], pts[-1]) <= self.link:
                clusters[0] = np.vstack([clusters.pop(), clusters[0]])
        out = []
        for cl in clusters:
            c = cl.mean(axis=0)
            spread = float(np.max(np.hypot(*(cl - c).T)))
            away = c - np.asarray(pose[:2])
            away = away / max(float(np.hypot(*away)), 1e-9)
            fit = _circle(cl) if len(cl) >= 4 else None
            if fit is not None and 0.5 * spread <= fit[1] <= 2.0 * spread + 0.05 and float((fit[0] - c) @ away) > 0:
                out.append(fit)
            else:
                out.append((c + 0.5 * spread * away, 1.5 * spread))
        return out

    def _predict(self, tr: _Track, t: float) -> None:
        dt = t - tr.t
        if dt <= 0:
            return
        F = np.eye(4)
        F[0, 2] = F[1, 3] = dt
        q = np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]]) * self.accel**2
        Q = np.zeros((4, 4))
        Q[np.ix_([0, 2], [0, 2])] = q
        Q[np.ix_([1, 3], [1, 3])] = q
        tr.x = F @ tr.x
        tr.P = F @ tr.P @ F.T + Q
        tr.t = t

    def observe(self, pose: Any, ranges: np.ndarray, fov: float, t: float) -> None:
        meas = self._clusters(pose, ranges, fov, t)
        self._tracks = [tr for tr in self._tracks if t - tr.seen <= self.coast]
        for tr in self._tracks:
            self._predict(tr, t)
        pairs = sorted(
            (float(np.hypot(*(tr.x[:2] - m[0]))), i, j) for i, tr in enumerate(self._tracks) for j, m in enumerate(meas)
        )
        used_t: set[int] = set()
        used_m: set[int] = set()
        H = np.eye(2, 4)
        for d, i, j in pairs:
            if i in used_t or j in used_m:
                continue
            tr = self._tracks[i]
            if d > self.gate + 3 * math.sqrt(max(tr.P[0, 0], tr.P[1, 1])):
                continue
            used_t.add(i)
            used_m.add(j)
            z, rad = meas[j]
            S = H @ tr.P @ H.T + np.eye(2) * self.noise**2
            y = z - tr.x[:2]
            if self.maneuver > 0 and float(y @ np.linalg.solve(S, y)) > self.maneuver:
                tr.P[2:, 2:] += np.eye(2) * self.v0**2
                S = H @ tr.P @ H.T + np.eye(2) * self.noise**2
            K = tr.P @ H.T @ np.linalg.inv(S)
            tr.x = tr.x + K @ y
            tr.P = (np.eye(4) - K @ H) @ tr.P
            s = math.hypot(tr.x[2], tr.x[3])
            if s > self.max_speed:
                tr.x[2:] *= self.max_speed / s
            tr.radius = max(rad, 0.8 * tr.radius + 0.2 * rad) if tr.hits < 3 else 0.8 * tr.radius + 0.2 * rad
            tr.seen = t
            tr.hits += 1
        for j, (z, rad) in enumerate(meas):
            if j not in used_m:
                P = np.diag([self.noise**2, self.noise**2, self.v0**2, self.v0**2])
                self._tracks.append(_Track(np.array([z[0], z[1], 0.0, 0.0]), P, rad, t, t))

    def update(self, pose: Any, ranges: np.ndarray, fov: float, t: float) -> np.ndarray:
        self.observe(pose, ranges, fov, t)
        out = [(tr.x[0], tr.x[1], tr.x[2], tr.x[3], tr.radius + self.pad, self.growth) for tr in self._tracks]
        return np.asarray(out, dtype=np.float64).reshape(-1, 6)


def _circle(pts: np.ndarray) -> tuple[np.ndarray, float] | None:
    m = pts.mean(axis=0)
    u, v = (pts - m).T
    sol, *_ = np.linalg.lstsq(np.column_stack([u, v, np.ones_like(u)]), -(u * u + v * v), rcond=None)
    D, E, F = sol
    r2 = 0.25 * (D * D + E * E) - F
    if not (np.isfinite(r2) and r2 > 0):
        return None
    return np.array([m[0] - 0.5 * D, m[1] - 0.5 * E]), float(math.sqrt(r2))


# --- the harness: a simulator host whose tracker is chosen ----------------------------------


class _Host(sim_module._Host):
    """``aahp.sim``'s host with the decisions' discs from ``self.chosen`` (a tracker with
    ``update``/``observe``), and the other tracker(s) fed the same scans for comparison."""

    chosen: Any
    others: dict[str, Any]
    log: list[dict[str, Any]]

    def setup(self, which: str, params: dict[str, float], diff: bool) -> None:
        self.diff = diff
        sc = self.sc
        old = OldTracker(sc, growth=0.4 if sc.track_growth is None else float(sc.track_growth))
        core = ScanTracker(sc, growth=sc.track_growth, **params)
        self.trackers = {"old": old, "core": core} if which == "old" or self.diff else {"core": core}
        self.which = which
        self.log = []

    def between(self, a: Any, b: Any, t0: float) -> None:
        if not self.scan_only:
            return
        for k in range(1, self.sub):
            f = k / self.sub
            t = t0 + f * self.dt
            self.movers_at(t)
            pk = (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), b[2])
            ranges = self.lidar(pk)
            for tr in self.trackers.values():
                tr.observe(pk, ranges, self.fov, t)

    def tick(self, t: float, pose: Any, vel: Any, tick: int) -> Any:
        nav, sc = self.nav, self.sc
        self.movers_at(t)
        ranges = self.lidar(pose)
        raw = {k: tr.update(pose, ranges, self.fov, t) for k, tr in self.trackers.items()}
        if self.diff:
            core_tracks = self.trackers["core"].tracks()
            truth = [(m.center_at(t), m.center_at(t + 0.1), m.bounding_radius) for m in self.movers]
            self.log.append({"t": t, "pose": pose, "raw": raw, "tracks": core_tracks, "truth": truth})
        discs = nav.imaged(raw[self.which])
        return nav._tick(t, pose, vel, ranges=ranges, angle_min=-0.5 * self.fov, angle_increment=self.inc,
                         range_max=sc.sensor_range, movers=discs)


def run(kind: str, seed: int, which: str, params: dict[str, float], diff: bool) -> tuple[Any, _Host]:
    sc = WORLDS[kind](seed)
    nav = sim_module.Navigator(sc, sim_module._resolve("aahp"))
    host = _Host(sc, nav, False)
    host.setup(which, params, diff)
    limit = sc.step_limit
    return host.run(limit, 0.0), host


def _nearest(discs: np.ndarray, c: Any) -> tuple[int, float]:
    if not len(discs):
        return -1, math.inf
    d = np.hypot(discs[:, 0] - c[0], discs[:, 1] - c[1])
    i = int(np.argmin(d))
    return i, float(d[i])


SUMMARY: collections.Counter[str] = collections.Counter()


def report(kind: str, seed: int, r: Any, host: _Host, last: int) -> None:
    print(f"== {kind} {seed}: {r.outcome} ({r.reason})")
    if r.outcome != "collision":
        return
    x, y = (float(v) for v in r.path[-1])
    tend = float(r.times[-1])
    named = re.search(r"walker (\d+)", r.reason)
    if named:
        hit = int(named.group(1))
    else:  # the nearest mover to the robot at the end
        dists = [math.dist(m.center_at(tend), (x, y)) - m.bounding_radius for m in host.movers]
        hit = int(np.argmin(dists)) if dists else -1
    if hit < 0:
        return
    print(f"   hit mover {hit} at t={tend:.2f}, robot at ({x:.2f}, {y:.2f})")
    for e in host.log[-last:]:
        c0, c1, rad = e["truth"][hit]
        v = ((c1[0] - c0[0]) / 0.1, (c1[1] - c0[1]) / 0.1)
        rng = math.dist(c0, e["pose"][:2])
        line = f"   t={e['t']:6.2f} truth ({c0[0]:6.2f},{c0[1]:6.2f}) v({v[0]:5.2f},{v[1]:5.2f}) r{rad:.2f} range {rng:4.2f}"
        for k in ("old", "core"):
            d = e["raw"][k]
            i, dd = _nearest(d, c0)
            line += f" | {k}: " + ("none" if i < 0 else f"err {dd:4.2f} v({d[i, 2]:5.2f},{d[i, 3]:5.2f}) r{d[i, 4]:.2f} g{d[i, 5]:.1f}")
        tr = e["tracks"]
        i, dd = _nearest(tr, c0)
        if i >= 0:
            flag = "M" if tr[i, 8] else ("S" if tr[i, 9] else "U")
            if dd > 0.5:
                flag = "-"
            SUMMARY[flag] += 1
            line += f" | track {flag} err {dd:4.2f} v({tr[i, 2]:5.2f},{tr[i, 3]:5.2f}) chi {tr[i, 6]:.1f}/{tr[i, 7]:.1f}"
        print(line)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["swap", "diff"])
    ap.add_argument("spec")
    ap.add_argument("--tracker", default="old", choices=["old", "core"])
    ap.add_argument("--params", default="{}")
    ap.add_argument("--last", type=int, default=6)
    a = ap.parse_args()
    params = json.loads(a.params)
    jobs = []
    for part in a.spec.split(","):
        kind, rng = part.split("=")
        lo, hi = (int(v) for v in rng.split(":"))
        jobs += [(kind, s) for s in range(lo, hi)]
    counts: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
    coll: dict[str, list[int]] = collections.defaultdict(list)
    for kind, seed in jobs:
        which = a.tracker if a.mode == "swap" else "core"
        r, host = run(kind, seed, which, params, a.mode == "diff")
        counts[kind][r.outcome] += 1
        if r.collisions:
            coll[kind].append(seed)
        if a.mode == "diff":
            report(kind, seed, r, host, a.last)
    for kind, c in counts.items():
        n = sum(c.values())
        print(f"{kind} [{a.tracker if a.mode == 'swap' else 'core'} {params}] reached {c['reached']}/{n}, collided {len(coll[kind])}: {dict(sorted(c.items()))}; collisions {coll[kind]}")
    if a.mode == "diff":
        print("the hit walker's nearest core track over the last decisions before each collision:", dict(SUMMARY))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
