"""The planners on a real robot: decide from one ``sensor_msgs/LaserScan`` at a time.

:class:`LocalPlanner` is a view of an :class:`aahp.Navigator` (the same object that runs
:func:`aahp.simulate` and the ROS 2 node) that answers one question: "from this pose, given this
scan, where next?". Each decision comes from the arguments of :meth:`LocalPlanner.decide`
alone (the pose, the scan's ranges and its angles, and the moving obstacles you pass), with the
navigator's goal checker and planner on exactly the obstacles that ``Scenario(sensing="scan")``
uses in simulation: the scan's hits (and the links between consecutive hits closer than the
robot's diameter); unseen space is taken as free. Nothing is tracked or remembered between two
calls except the planner's progress along its path (``aahp-core``'s
``Navigator::decide_scan``). The ROS 2 node (:mod:`aahp.ros`, ``docs/ros.md``) hosts the
whole :class:`aahp.Navigator` instead (perception, recovery and the velocity controller).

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
from aahp.nav.navigator import Navigator
from aahp.nav.planners import AAHP, Planner
from aahp.worlds.scenario import DEFAULTS, Scenario
from aahp.worlds.world import World

_S = DEFAULTS["sensor"]


class LocalPlanner:
    """A planner deciding from lidar scans alone: a view of an :class:`aahp.Navigator`.

    Parameters
    ----------
    planner : Planner
        ``aahp.AAHP()``, ``aahp.AHP(...)``, ``aahp.APF()``, ``aahp.DWA()``, ... (its parameters
        are used as given). ``aahp.ORCA()`` needs the movers' states, not a scan: it is refused.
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
    goal_tolerance : float, optional
        Within this distance (m) of the goal the next pose is the goal itself when that move is
        clear in the scan (the navigator's goal checker). Default: the step, as in a Scenario.

    Attributes
    ----------
    navigator : Navigator
        The navigator the decisions come from (jump kinematics, no recovery, no tracker or
        memory), around ``scenario``: a map-less :class:`aahp.Scenario` centred on the goal
        whose world is never queried (decisions come from the scan).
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
        goal_tolerance: float | None = None,
    ) -> None:
        from aahp.worlds.scenario import _count, _non_negative, _positive, _tuple

        self.planner = AAHP() if planner is None else planner
        if not isinstance(self.planner, Planner):
            raise _aahp.UnknownMethodError(f"planner must be an aahp planner object, got {type(self.planner).__name__}")
        _positive("robot_radius", robot_radius)
        _positive("step_length", step_length)
        self.robot_radius, self.step_length = float(robot_radius), float(step_length)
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
        if goal_tolerance is not None:
            _positive("goal_tolerance", goal_tolerance)
        if path is None:
            ref = np.asarray([self.goal], dtype=np.float64)
        else:
            ref = np.ascontiguousarray(path, dtype=np.float64)
            if ref.ndim != 2 or ref.shape[1] != 2 or len(ref) == 0 or not np.isfinite(ref).all():
                raise _aahp.ShapeError(f"path must be a finite (M, 2) array with M >= 1, got shape {ref.shape}")
        self.path = ref
        # A map-less scenario: an empty square centred on the goal (the planners' world is never
        # queried when they decide from a scan; A* does not run, the path is given).
        side = 4.0 * (self.sensor_range + self.step_length + self.robot_radius)
        gx, gy = self.goal
        self.scenario = Scenario(
            World(size=(side, side), origin=(gx - side / 2, gy - side / 2)), start=(gx, gy, 0.0), goal=(gx, gy),
            robot_radius=self.robot_radius, sensor_range=self.sensor_range, step_length=self.step_length,
            fov=self.fov, n_candidates=self.n_candidates, n_rays=self.n_rays, feasibility=feasibility,
            safety_ratio=safety_ratio, sensing="scan", scan_margin=self.scan_margin, predict="none",
            replan="never", recovery="none", goal_tolerance=goal_tolerance, astar_resolution=self.step_length,
        )
        self.navigator = Navigator(self.scenario, self.planner, path=ref)
        if not isinstance(self.navigator._core, _aahp.Navigator):
            raise _aahp.UnknownMethodError(
                f"{type(self.planner).__name__} decides from the movers' states, not from a scan: "
                "use aahp.Navigator with world sensing"
            )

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

        Within ``goal_tolerance`` of the goal the next pose is the goal when the move there is
        clear; standing on the goal, it is ``pose`` itself.
        """
        from aahp.worlds.scenario import _tuple, scan_margin_at
        from aahp.worlds.world import _array, _real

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
        out = self.navigator._core.decide_scan((x, y, th), r, a0, inc, rmax, margin, horizon, discs)
        status, to = out[2], out[4]
        if status == "stuck":
            return None
        if status == "reached":
            return (x, y, th)
        return to


__all__ = ["LocalPlanner"]
