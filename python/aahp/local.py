"""The planners on a real robot: decide from one ``sensor_msgs/LaserScan`` at a time.

:class:`LocalPlanner` wraps any planner of :mod:`aahp.planners` and makes each decision from the
arguments of :meth:`LocalPlanner.decide` alone (the pose, the scan's ranges and its angles), with
exactly the code that ``Scenario(sensing="scan")`` uses in simulation: the scan's hits (and the
links between consecutive hits closer than the robot's diameter) are the only obstacles; unseen
space is taken as free. The ROS 2 node (:mod:`aahp.ros`, ``docs/ros.md``) hosts the whole
:class:`aahp.Navigator` instead (decisions, recovery and the velocity controller).

>>> import math, numpy as np, aahp
>>> lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
>>> ranges = np.full(181, np.inf)          # nothing in sight
>>> nxt = lp.decide(pose=(0.0, 0.0, 0.0), ranges=ranges, angle_min=-math.pi / 2,
...                 angle_increment=math.pi / 180)
>>> [round(v, 6) for v in nxt]
[0.5, 0.0, 0.0]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aahp import _aahp
from aahp.planners import AAHP, Planner
from aahp.scenario import DEFAULTS

_S = DEFAULTS["sensor"]


class _Spec:
    """What a planner's ``build`` reads of a scenario, for a planner that has no world: the
    placeholder world is never queried (decisions come from the scan)."""

    def __init__(self, lp: LocalPlanner) -> None:
        self._lp = lp
        self.goal = lp.goal
        self.sensor_range = lp.sensor_range
        self.robot_radius = lp.robot_radius
        self.step = lp.step_length
        self.step_length = lp.step_length
        self.fov = lp.fov
        self.n_rays = lp.n_rays
        self.robot_speed = 1.0
        self._core = _aahp.WorldCore((1.0, 1.0), (0.0, 0.0), [])

    def _world_core(self) -> Any:
        return self._core

    def _sensor(self) -> tuple[float, float, float, float, float, int, int, int, str, str, bool]:
        lp = self._lp
        return (lp.robot_radius, lp.sensor_range, lp.step_length, lp.fov, lp.fov, lp.n_candidates,
                lp.n_rays, lp.n_rays, lp.feasibility, lp.safety_ratio, bool(_S["dwell_go_on"]))


class LocalPlanner:
    """A planner deciding from lidar scans alone.

    Parameters
    ----------
    planner : Planner
        ``aahp.AAHP()``, ``aahp.AHP(...)``, ``aahp.APF()``, ... (its parameters are used as given).
    robot_radius : float
        m.
    step_length : float
        Distance (m) to the proposed next pose (the candidate circle's radius).
    goal : (x, y)
        In the frame of the poses you pass.
    path : array_like (M, 2), optional
        A global plan to follow (e.g. from Nav2's planner); ``None``: aim at the goal.
    sensor_range : float, optional
        The lidar's range (m); returns at or beyond it are "no return". Default: 7 steps (the
        inverse of :meth:`aahp.Scenario.for_robot`'s step rule); pass your scan's ``range_max``.
    fov, n_candidates, n_rays, feasibility, safety_ratio, scan_margin
        As for :class:`aahp.Scenario` (candidates over ``fov``, ``n_rays`` per global-stage scan,
        the scan's obstacles taken ``scan_margin`` larger: default half the gap between two rays of
        the scan at ``step_length + 2 robot_radius``, as in simulation).
    """

    def __init__(
        self,
        planner: Planner | None = None,
        *,
        robot_radius: float,
        step_length: float,
        goal: Any,
        path: Any = None,
        sensor_range: float | None = None,
        fov: float = _S["fov"],
        n_candidates: int = _S["n_candidates"],
        n_rays: int = _S["n_rays"],
        feasibility: str = _S["feasibility"],
        safety_ratio: str = _S["safety_ratio"],
        scan_margin: float | None = None,
    ) -> None:
        from aahp.scenario import _count, _positive, _tuple

        self.planner = AAHP() if planner is None else planner
        if not isinstance(self.planner, Planner):
            raise _aahp.UnknownMethodError(f"planner must be an aahp planner object, got {type(self.planner).__name__}")
        _positive("robot_radius", robot_radius)
        _positive("step_length", step_length)
        self.robot_radius, self.step_length = float(robot_radius), float(step_length)
        from aahp.scenario import _non_negative

        if scan_margin is not None:
            _non_negative("scan_margin", scan_margin)
        self.scan_margin = None if scan_margin is None else float(scan_margin)
        self.sensor_range = 7.0 * self.step_length if sensor_range is None else sensor_range
        _positive("sensor_range", self.sensor_range)
        self.sensor_range = float(self.sensor_range)
        _positive("fov", fov)
        _count("n_candidates", n_candidates)
        _count("n_rays", n_rays)
        self.fov, self.n_candidates, self.n_rays = float(fov), int(n_candidates), int(n_rays)
        self.feasibility, self.safety_ratio = feasibility, safety_ratio
        self.goal = _tuple("goal", goal, 2)
        if path is None:
            ref = np.asarray([self.goal], dtype=np.float64)
        else:
            ref = np.ascontiguousarray(path, dtype=np.float64)
            if ref.ndim != 2 or ref.shape[1] != 2 or len(ref) == 0 or not np.isfinite(ref).all():
                raise _aahp.ShapeError(f"path must be a finite (M, 2) array with M >= 1, got shape {ref.shape}")
        self.path = ref
        spec = _Spec(self)
        try:
            _aahp.check_config(spec._sensor(), 1, None, 1.0, 1, 1.0)
        except _aahp.AahpError as e:
            raise _aahp.ScenarioError(str(e)) from None
        uses = getattr(self.planner, "uses_astar", False)
        self._core = self.planner.build(spec, ref if uses else None)  # type: ignore[arg-type]

    def decide(
        self,
        pose: Any,
        ranges: Any,
        angle_min: float,
        angle_increment: float,
        range_max: float | None = None,
        movers: Any = None,
        dt: float = 0.0,
        dwell: float = 0.0,
    ) -> tuple[float, float, float] | None:
        """The next pose ``(x, y, theta)`` from one scan, or ``None`` when no move is feasible.

        ``ranges[i]`` is measured at angle ``angle_min + i * angle_increment`` from the heading
        (the ``sensor_msgs/LaserScan`` convention); ``inf``, ``NaN`` and values ``>= range_max``
        (default: ``sensor_range``) are "no return". ``movers``, an optional ``(n, 5)`` array of
        tracked moving obstacles ``(cx, cy, vx, vy, radius)`` (m, m/s), or ``(n, 6)`` with the
        radius's growth over the prediction (m/s) last, are checked in space and time over the
        ``dt`` seconds the move takes and ``dwell`` seconds after it.
        """
        from aahp.scenario import _tuple, scan_margin_at
        from aahp.world import _array, _real

        x, y, th = _tuple("pose", pose, 3)
        r = _array(ranges, "ranges")
        if r.ndim != 1:
            raise _aahp.ShapeError(f"ranges must be 1-D, got shape {r.shape}")
        rmax = self.sensor_range if range_max is None else _real(range_max, "range_max")
        a0, inc = _real(angle_min, "angle_min"), _real(angle_increment, "angle_increment")
        margin = self.scan_margin
        if margin is None:
            margin = scan_margin_at(inc, self.step_length, self.robot_radius) if math.isfinite(inc) else 0.0
        discs = None
        if movers is not None:
            discs = _array(movers, "movers")
            if discs.ndim != 2 or discs.shape[1] not in (5, 6):
                raise _aahp.ShapeError(f"movers must have shape (n, 5) or (n, 6), got {discs.shape}")
        horizon = (_real(dt, "dt"), _real(dwell, "dwell"))
        status, nx, ny, nth, _, _ = self._core.step_scan(x, y, th, r, a0, inc, rmax, margin, discs, horizon)
        if status == "stuck":
            return None
        return (nx, ny, nth)


__all__ = ["LocalPlanner"]
