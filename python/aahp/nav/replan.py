"""Replanning the A* reference path around obstacles the map does not know (``replan="blocked"``).

The robot keeps the obstacles it has sensed: the hits of its own lidar scans that the map does
not explain (farther than ``tolerance`` from every mapped obstacle), as cells of the A* grid,
each kept for ``memory`` seconds after it was last seen (so a worker who walked away stops
blocking the plan). When the part of the reference path ahead of the robot, within its lidar
range, passes within ``r + astar_margin`` of an obstacle seen in the current scan, A* is re-run
(the core's :func:`plan_reference_path`, with its fallbacks and line-of-sight shortcut) on the
map plus the sensed cells, at most once every ``min_interval`` steps. Only what the lidar saw
enters the plan: the robot knows nothing it could not see. The cells and ``blocked`` are the
core's ``nav::Memory`` (plain ``f64`` arithmetic: the same on every machine of one kind).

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

from typing import Any

import numpy as np

from aahp import _aahp
from aahp.worlds.world import World


class Replanner:
    """State of the sensed-obstacle map of one episode: the core's ``nav::Memory`` (the seen
    cells and ``blocked``), the rate bound, and the A* re-plan through the core.

    Parameters
    ----------
    scenario : Scenario
    min_interval : int
        Fewest steps between two replans (the rate bound).
    memory : float
        Seconds a sensed cell is kept after it was last seen.
    """

    def __init__(self, scenario: Any, min_interval: int = 3, memory: float = 30.0) -> None:
        sc = self.scenario = scenario
        self.min_interval = int(min_interval)
        self.memory = float(memory)
        self.last = -(10**9)
        self.replans = 0
        self.res = sc.astar_grid[0]
        self.origin = sc.world.origin
        self.tolerance = max(0.75 * self.res, 1e-6)
        self.reach = sc.robot_radius + sc.astar_grid[1]
        fov, rays = sc.lidar
        self._fov = float(fov)
        inc = self._fov / (rays - 1) if rays > 1 else 0.0
        self._core = _aahp.Memory(
            sc._world_core(), -0.5 * self._fov, inc, int(rays), float(sc.sensor_range), float(self.res),
            (float(self.origin[0]), float(self.origin[1])), float(self.tolerance), 2.0 * float(sc.robot_radius),
            float(self.reach), float(sc.sensor_range), self.memory,
        )

    @property
    def cells(self) -> list[tuple[int, int]]:
        """The remembered cells ``(i, j)`` of the A* grid (x index, y index), sorted."""
        return [(int(i), int(j)) for i, j in self._core.cells()]

    def observe(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> np.ndarray:
        """Record the hits of one scan the map does not explain; returns them as chords
        ``(k, 4)`` ``(x0, y0, x1, y1)``: each hit, and each link between the hits of consecutive
        rays closer than the robot's diameter."""
        if abs(float(fov) - self._fov) > 1e-12:
            raise _aahp.ShapeError(f"fov {fov} differs from the scenario's lidar ({self._fov})")
        return self._core.observe((float(pose[0]), float(pose[1]), float(pose[2])), np.ascontiguousarray(ranges, dtype=np.float64), float(t))

    def blocked(self, path: np.ndarray, pos: tuple[float, float], seen: np.ndarray) -> bool:
        """Whether the path ahead (within the lidar range) passes within ``r + margin`` of the
        chords ``seen`` (from :meth:`observe`)."""
        return bool(self._core.blocked(np.ascontiguousarray(path, dtype=np.float64), (float(pos[0]), float(pos[1])),
                                       np.ascontiguousarray(seen, dtype=np.float64).reshape(-1, 4)))

    def replan(self, pos: tuple[float, float], step: int, t: float) -> np.ndarray | None:
        """A new reference path from ``pos`` on the map plus the sensed cells, or ``None`` (rate
        bound, or no path)."""
        if step - self.last < self.min_interval:
            return None
        self.last = step
        sc = self.scenario
        ref = self._core.replan(float(t), (float(pos[0]), float(pos[1])), sc.goal, float(sc.robot_radius), float(self.res),
                                float(sc.astar_grid[1]), bool(sc.astar_shortcut), grid_arg(sc.world))
        if ref is None:
            return None
        self.replans += 1
        return np.asarray(ref)

    def _world(self) -> World:
        """The map plus the sensed cells (the core's ``Memory::world_with_cells``)."""
        return World._wrap(self._core.world_with_cells(grid_arg(self.scenario.world)), None)


def grid_arg(world: World) -> tuple[np.ndarray, float, tuple[float, float]] | None:
    """``world``'s occupancy grid as the core takes it, ``(occupied, resolution, origin)``, or
    None for a map of shapes."""
    g = world.grid
    if g is None:
        return None
    return (np.ascontiguousarray(g.occupied, dtype=np.bool_), float(g.resolution),
            (float(g.origin[0]), float(g.origin[1])))


__all__ = ["Replanner", "grid_arg"]
