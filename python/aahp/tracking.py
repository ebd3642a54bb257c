"""Moving obstacles as the robot can know them: from its own scans (tracking) or, in the
simulator's exact world, from the movers themselves.

Both give the planner a list of moving discs ``(cx, cy, vx, vy, radius[, growth])`` that the
core checks in space and time over one step (``aahp-core``'s ``planner::WithMovers``): a
candidate whose move would meet a disc moving at its velocity (its radius growing at ``growth``
m/s over the prediction) is infeasible, and eq. 15/18 see the discs where they will be at the
end of the step. :func:`wall_images` adds the mirror image of a disc whose course runs into a
mapped wall (a mover turns there; it does not walk through).

The scan tracker (:class:`ScanTracker`) knows nothing but the scans and the map the robot was
given: hits that the map does not explain are clustered along the scan, fitted with circles and
tracked by constant-velocity Kalman filters, fed by every scan of the lidar (``scan_rate``), not
only the scans of decisions.

>>> import aahp, numpy as np
>>> w = aahp.World(size=(20, 20))
>>> sc = aahp.Scenario(w, (2, 10, 0), (18, 10), robot_radius=0.3, sensor_range=5.0)
>>> t = ScanTracker(sc)
>>> for k in range(6):  # a 0.4 m disc 3 m ahead moving up at 1 m/s, scanned at 10 Hz
...     seen = aahp.World(size=(20, 20), obstacles=[aahp.Circle(5, 10 + 0.1 * k, 0.4)])
...     discs = t.update((2, 10, 0), seen.scan((2, 10, 0), np.pi, 181, 5.0), np.pi, 0.1 * k)
>>> len(discs), round(float(discs[0, 1]), 2), round(float(discs[0, 3]), 1), round(float(discs[0, 4]), 2)
(1, 10.5, 1.0, 0.55)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np


def unexplained_hits(
    scenario: Any, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, tolerance: float
) -> tuple[np.ndarray, np.ndarray]:
    """The hits of one scan that the map does not explain: ``(ray indices (k,), points (k, 2))``,
    in ray order. A hit is a range short of the lidar's; it is unexplained when it lies farther
    than ``tolerance`` from every obstacle of the scenario's map."""
    n = len(ranges)
    idx = np.flatnonzero(ranges < scenario.sensor_range * (1 - 1e-9))
    ang = pose[2] + (np.linspace(-0.5 * fov, 0.5 * fov, n) if n > 1 else np.zeros(1))[idx]
    pts = np.column_stack([pose[0] + ranges[idx] * np.cos(ang), pose[1] + ranges[idx] * np.sin(ang)])
    if len(pts):
        keep = np.atleast_1d(scenario.world.clearance(pts)) > tolerance
        idx, pts = idx[keep], pts[keep]
    return idx, pts


def exact_discs(scenario: Any, t: float, dt: float, movers: Any = None) -> np.ndarray:
    """The scenario's movers (or ``movers``, the episode's: reactive ones as their simulated
    tracks, which continue at their current velocity past the present) as discs moving over
    ``[t, t + dt]`` (world sensing)."""
    ms = list(scenario.movers if movers is None else movers)
    # A reactive mover may change course (it gives way to others): its disc grows at
    # ``track_growth`` m/s over the prediction, as a tracked one's; a route is known exactly.
    reactive = [bool(getattr(m, "reactive", False)) for m in ms]
    out = []
    for m, r in zip(ms, reactive):
        c0, c1 = m.center_at(t), m.center_at(t + dt)
        v = ((c1[0] - c0[0]) / dt, (c1[1] - c0[1]) / dt) if dt > 0 else (0.0, 0.0)
        row = (c0[0], c0[1], v[0], v[1], m.bounding_radius)
        out.append((*row, float(scenario.track_growth) if r else 0.0) if any(reactive) else row)
    return np.asarray(out, dtype=np.float64).reshape(-1, 6 if any(reactive) else 5)


@dataclass
class _Track:
    x: np.ndarray  # (4,) position (m) and velocity (m/s)
    P: np.ndarray  # (4, 4) its covariance
    radius: float
    t: float  # time of x
    seen: float  # when it was last matched to a cluster
    hits: int = 1


@dataclass
class ScanTracker:
    """Tracks the scan clusters the map does not explain, with a constant-velocity Kalman filter
    per track (scan sensing).

    Every scan (:meth:`observe`; the simulator feeds it at ``scan_rate`` while the robot moves,
    not only at decisions) is cut into clusters of unexplained hits (consecutive rays whose hits
    are closer than ``link`` m). Hits in cells (``cell`` m) that have been hit in every scan for
    ``settle`` s are static (a box the map does not know, a worker who stopped): they stay in the
    scan the planner sees, but are not tracked. (From a moving robot the cells at the ends of a
    box's face come and go, and give short-lived tracks; counting the neighbours of settled
    cells as settled removed those but lost walkers next to boxes: more collisions, measured.)
    A cluster's centre and radius come from a circle fit when it is plausible (its radius between half and twice the cluster's spread, its centre
    beyond the hits), otherwise from the centroid moved back by half the spread with radius 1.5
    spread. Clusters are matched one to one to the predicted tracks, nearest first, within
    ``gate`` m plus three position deviations; a track's filter (white-acceleration process noise
    ``accel``, measurement noise ``noise``) re-learns the velocity when the innovation is
    improbable (chi-square above ``maneuver``: a walker turning round), and an unmatched track is
    kept for ``coast`` s. Speeds are capped at ``max_speed``.

    :meth:`update` returns the tracks as moving discs ``(cx, cy, vx, vy, radius + pad, growth)``:
    the disc's radius grows at ``growth`` m/s over the prediction (a walker may change course;
    measured in ``docs/dynamic.md``).
    """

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

    def _clusters(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> list[tuple[np.ndarray, float]]:
        sc = self.scenario
        n = len(ranges)
        idx, pts = unexplained_hits(sc, pose, ranges, fov, max(0.75 * sc.astar_grid[0], 2 * sc.margin, 1e-6))
        if self.settle > 0 and len(pts):
            keep = np.ones(len(pts), bool)
            cells = self._cells
            for k, (px, py) in enumerate(pts):
                key = (int(math.floor(px / self.cell)), int(math.floor(py / self.cell)))
                first, last = cells.get(key, (t, t))
                if t - last > 0.35:  # not hit for a while: its streak starts again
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
            # A full-circle scan: the last and first clusters may be one.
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
                # The hits lie on the near side of the obstacle: its centre is about half the
                # visible width behind their centroid.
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

    def observe(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> None:
        """Take one scan at time ``t`` (s) from ``pose``."""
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
                tr.P[2:, 2:] += np.eye(2) * self.v0**2  # it turned: learn its velocity anew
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

    def update(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> np.ndarray:
        """Take the scan of a decision and return the tracks as discs ``(k, 6)``."""
        self.observe(pose, ranges, fov, t)
        out = [(tr.x[0], tr.x[1], tr.x[2], tr.x[3], tr.radius + self.pad, self.growth) for tr in self._tracks]
        return np.asarray(out, dtype=np.float64).reshape(-1, 6)


def _circle(pts: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Algebraic (Kasa) circle fit of ``pts`` (k, 2): ``(centre, radius)``, or None."""
    m = pts.mean(axis=0)
    u, v = (pts - m).T
    sol, *_ = np.linalg.lstsq(np.column_stack([u, v, np.ones_like(u)]), -(u * u + v * v), rcond=None)
    D, E, F = sol
    r2 = 0.25 * (D * D + E * E) - F
    if not (np.isfinite(r2) and r2 > 0):
        return None
    return np.array([m[0] - 0.5 * D, m[1] - 0.5 * E]), float(math.sqrt(r2))


def wall_images(world: Any, discs: np.ndarray, horizon: float, min_cos: float = 0.2) -> np.ndarray:
    """The discs plus, for each one whose straight course meets a mapped obstacle within
    ``horizon`` s, its mirror image in that obstacle's surface (moved back by its radius): a
    mover cannot walk through a wall, and the image is where it would be were it to turn back
    there. Grazing courses (cosine of incidence below ``min_cos``) get no image. The surface
    normal is the gradient of the map's clearance just before the hit."""
    out = [discs]
    for row in discs:
        cx, cy, vx, vy, r = (float(v) for v in row[:5])
        s = math.hypot(vx, vy)
        if s < 1e-6:
            continue
        ux, uy = vx / s, vy / s
        reach = s * horizon + 2 * r
        d = float(world.cast_ray((cx, cy), math.atan2(uy, ux), reach))
        if not d < reach:
            continue
        px, py = cx + ux * max(d - 0.02, 0.0), cy + uy * max(d - 0.02, 0.0)
        e = 0.01
        g = np.atleast_1d(world.clearance(np.array([[px + e, py], [px - e, py], [px, py + e], [px, py - e]])))
        n = np.array([g[0] - g[1], g[2] - g[3]])
        nn = float(np.hypot(*n))
        if nn < 1e-9:
            continue
        n /= nn
        cos = -(ux * n[0] + uy * n[1])
        if cos < min_cos:
            continue
        back = d - r / cos  # how far the centre goes before the disc touches the surface
        if back > s * horizon:
            continue
        pc = np.array([cx + ux * max(back, 0.0), cy + uy * max(back, 0.0)])
        c, v = np.array([cx, cy]), np.array([vx, vy])
        img = np.array(row, dtype=np.float64)
        img[:2] = c - 2 * float((c - pc) @ n) * n
        img[2:4] = v - 2 * float(v @ n) * n
        out.append(img[None, :])
    return np.vstack(out)


__all__ = ["ScanTracker", "exact_discs", "unexplained_hits", "wall_images"]
