"""Replanning the A* reference path around obstacles the map does not know (``replan="blocked"``).

The robot keeps the obstacles it has sensed: the hits of its own lidar scans that the map does
not explain (farther than ``tolerance`` from every mapped obstacle), as cells of the A* grid,
each kept for ``memory`` seconds after it was last seen (so a worker who walked away stops
blocking the plan). When the part of the reference path ahead of the robot, within its lidar
range, passes within ``r + astar_margin`` of an obstacle seen in the current scan, A* is re-run
(the core's :func:`plan_reference_path`, with its fallbacks and line-of-sight shortcut) on the
map plus the sensed cells, at most once every ``min_interval`` steps. Only what the lidar saw
enters the plan: the robot knows nothing it could not see.

>>> import aahp
>>> w = aahp.World(size=(30, 10))
>>> sc = aahp.Scenario(w, (2, 5, 0), (28, 5), robot_radius=0.3, sensor_range=4.0, step_length=1.0,
...                    unknown=[aahp.Rect(14, 3, 15, 7)],
...                    replan="blocked")
>>> res = aahp.simulate(sc, "aahp")
>>> res.success, res.replans >= 1
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from aahp import _aahp
from aahp.tracking import unexplained_hits
from aahp.world import Rect, World


@dataclass
class Replanner:
    """State of the sensed-obstacle map of one episode.

    Parameters
    ----------
    scenario : Scenario
    min_interval : int
        Fewest steps between two replans (the rate bound).
    memory : float
        Seconds a sensed cell is kept after it was last seen.
    """

    scenario: Any
    min_interval: int = 3
    memory: float = 30.0
    cells: dict[tuple[int, int], float] = field(default_factory=dict)
    last: int = -(10**9)
    replans: int = 0
    _seg: int = 0

    def __post_init__(self) -> None:
        sc = self.scenario
        self.res = sc.astar_grid[0]
        self.origin = sc.world.origin
        self.tolerance = max(0.75 * self.res, 1e-6)
        self.reach = sc.robot_radius + sc.astar_grid[1]

    def observe(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> np.ndarray:
        """Record the hits of one scan the map does not explain; returns them as chords
        ``(k, 4)`` ``(x0, y0, x1, y1)``: each hit, and each link between consecutive hits."""
        sc = self.scenario
        idx, new = unexplained_hits(sc, pose, ranges, fov, self.tolerance)
        if not len(new):
            return np.zeros((0, 4))
        for x, y in new:
            self.cells[(int(math.floor((x - self.origin[0]) / self.res)), int(math.floor((y - self.origin[1]) / self.res)))] = t
        # Chords between the unexplained hits of consecutive rays closer than the robot's
        # diameter: the surface the path must not cross (a lone hit is a chord of length 0).
        link = (np.diff(idx) == 1) & (np.hypot(*np.diff(new, axis=0).T) < 2 * sc.robot_radius) if len(new) > 1 else np.zeros(0, bool)
        chords = [np.column_stack([new, new])]
        if link.any():
            chords.append(np.column_stack([new[:-1][link], new[1:][link]]))
        return np.vstack(chords)

    def blocked(self, path: np.ndarray, pos: tuple[float, float], seen: np.ndarray) -> bool:
        """Whether the path ahead (within the lidar range) passes within ``r + margin`` of the
        chords ``seen`` (from :meth:`observe`)."""
        if len(seen) == 0 or len(path) < 2:
            return False
        # The robot's projection onto the path (segments from the last one on, monotone).
        a, b = path[:-1], path[1:]
        ab = b - a
        l2 = np.maximum(np.sum(ab * ab, axis=1), 1e-18)
        u = np.clip(np.sum((np.asarray(pos) - a) * ab, axis=1) / l2, 0.0, 1.0)
        q = a + u[:, None] * ab
        d2 = np.sum((q - np.asarray(pos)) ** 2, axis=1)
        k = int(np.argmin(d2[self._seg :])) + self._seg
        self._seg = k
        # Sample the path ahead every half cell, up to the lidar range along it.
        pts = [q[k]]
        travelled = 0.0
        for s0, s1 in zip([q[k], *path[k + 1 : -1]], path[k + 1 :]):
            L = float(np.hypot(*(s1 - s0)))
            m = max(int(math.ceil(L / (0.5 * self.res))), 1)
            for t in np.linspace(0, 1, m + 1)[1:]:
                pts.append(s0 + t * (s1 - s0))
                travelled += L / m
                if travelled > self.scenario.sensor_range:
                    break
            if travelled > self.scenario.sensor_range:
                break
        p = np.asarray(pts)
        a, b = seen[:, :2], seen[:, 2:]
        ab = b - a
        l2 = np.maximum(np.sum(ab * ab, axis=1), 1e-18)
        t = np.clip(np.einsum("pkj,kj->pk", p[:, None, :] - a[None], ab) / l2, 0.0, 1.0)
        c = a[None] + t[..., None] * ab[None]
        d = np.hypot(p[:, None, 0] - c[..., 0], p[:, None, 1] - c[..., 1])
        return bool(np.any(d <= self.reach))

    def replan(self, pos: tuple[float, float], step: int, t: float) -> np.ndarray | None:
        """A new reference path from ``pos`` on the map plus the sensed cells, or ``None`` (rate
        bound, or no path)."""
        if step - self.last < self.min_interval:
            return None
        self.last = step
        for key, seen_at in list(self.cells.items()):
            if t - seen_at > self.memory:
                del self.cells[key]
        sc = self.scenario
        world = self._world()
        ref = _aahp.plan_reference_path(
            world._core, pos, sc.goal, sc.robot_radius, self.res, sc.astar_grid[1], sc.astar_shortcut
        )
        if ref is None:
            return None
        self.replans += 1
        self._seg = 0
        return np.asarray(ref[2])

    def _world(self) -> World:
        sc = self.scenario
        w = sc.world
        ox, oy = self.origin
        r = self.res
        if w.grid is not None:
            g = w.grid
            occ = np.array(g.occupied, copy=True)
            gr = float(g.resolution)
            gx, gy = g.origin
            for i, j in self.cells:
                cx, cy = ox + (i + 0.5) * r, oy + (j + 0.5) * r
                c, rr = int((cx - gx) // gr), int((cy - gy) // gr)
                if 0 <= rr < occ.shape[0] and 0 <= c < occ.shape[1]:
                    occ[rr, c] = True
            return World.from_grid(occ, resolution=gr, origin=(gx, gy))
        extra = [Rect(ox + i * r, oy + j * r, ox + (i + 1) * r, oy + (j + 1) * r) for i, j in self.cells]
        return World(size=w.size, origin=w.origin, obstacles=[*w.obstacles, *extra])


__all__ = ["Replanner"]
