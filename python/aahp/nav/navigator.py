"""The robot side of an episode, one call per control tick: :class:`Navigator`.

The same object runs in :func:`aahp.simulate` and on a robot (the ROS 2 node hosts it there).
Each tick it takes the time, the robot's pose and velocity and, when there is one, a new lidar
scan, and returns a :class:`Command`: the velocity ``(v, w)``, the status (``"driving"``,
``"recovering"``, ``"reached"`` or ``"stuck"``), the point it drives to and, when stuck, why.

Inside, in this order: perception (the moving-obstacle tracker fed by the scans), memory and
re-planning (the cells the scans have seen, and A* on the map plus them when the path is
blocked), then one tick of the core's navigator (``aahp_core::navigator``: goal checker,
planner, recovery, controller and collision guard). See ``docs/planners.md``, "Kinematics and
the navigator".

>>> import math, numpy as np, aahp
>>> sc = aahp.Scenario(aahp.World(size=(10.0, 10.0)), start=(1.0, 1.0, 0.0), goal=(9.0, 1.0),
...                    robot_radius=0.3, sensor_range=3.5, step_length=0.5, sensing="scan",
...                    kinematics="unicycle")
>>> nav = aahp.Navigator(sc, "aahp")
>>> scan = aahp.LaserScan(np.full(360, np.inf), angle_min=-math.pi, angle_increment=math.pi / 180,
...                       range_max=3.5)
>>> cmd = nav.tick(0.0, pose=(1.0, 1.0, 0.0), velocity=(0.0, 0.0), scan=scan)
>>> cmd.status, round(cmd.v, 3), cmd.w      # accelerating straight at 1 m/s^2 for 50 ms
('driving', 0.05, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from aahp import _aahp
from aahp.nav.planners import APF, Planner, planner_from_name
from aahp.nav.replan import grid_arg
from aahp.worlds.scenario import MOTION, Scenario
from aahp.nav.tracking import scan_tolerance, wall_images

STATUSES = ("driving", "recovering", "reached", "stuck")
#: With unicycle kinematics the navigator decides again once the robot is within this fraction
#: of a step of the point it drives to (or after two steps' time). Deciding at every scan
#: anchors AAHP's rotation objective to a heading the base has not yet turned from (on a 20 m box
#: world the robot held its start heading for 14 m: 34.8 m travelled against 26.0 m with
#: "jump"); half a step gives the decisions of "jump", each from a pose already turned.
REDECIDE = 0.5
#: With unicycle kinematics the planner plans for a disc this fraction of the robot radius
#: larger (giving way to the robot's own clearance): the arc the base drives leaves the chord
#: the planner checked.
TRACKING_MARGIN = 0.1
#: Relative slack of the "at most one turn" check of a scan: ``sensor_msgs/LaserScan`` carries its
#: angles as float32, and a full turn of 360 rays ``2 pi / 359`` apart is 2 pi + 3e-7 rad there.
FAN_SLACK = 1e-6


@dataclass(frozen=True)
class LaserScan:
    """One lidar scan in the ``sensor_msgs/LaserScan`` convention.

    Ray ``i`` points at ``heading + angle_min + i * angle_increment``; a range that is ``inf``,
    NaN, above ``range_max`` or below ``range_min`` is "no return" (nothing within range).

    ``angle_max`` (optional, as ROS gives it) must agree with the others: the last ray is at
    ``angle_min + (n - 1) * angle_increment``.

    Raises :class:`aahp.InvalidValueError` for an empty or non-1-D ``ranges``, non-finite
    angles, a non-positive ``range_max``, a fan of more than a full turn, or an ``angle_max``
    that disagrees with the number of ranges.
    """

    ranges: np.ndarray
    angle_min: float
    angle_increment: float
    range_max: float
    range_min: float = 0.0
    angle_max: float | None = None

    def __post_init__(self) -> None:
        try:
            r = np.array(self.ranges, dtype=np.float64)
        except (TypeError, ValueError):
            raise _aahp.InvalidValueError(f"LaserScan.ranges: expected numbers, got {self.ranges!r}") from None
        if r.ndim != 1 or r.size == 0:
            raise _aahp.InvalidValueError(f"LaserScan.ranges: expected a non-empty 1-D array, got shape {r.shape}")
        names = ("angle_min", "angle_increment", "range_max", "range_min")
        vals = (self.angle_min, self.angle_increment, self.range_max, self.range_min)
        # Plain finite floats (what a driver gives) skip the per-field checks.
        if not all(type(v) is float and math.isfinite(v) for v in vals):
            for name, v in zip(names, vals):
                if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
                    raise _aahp.InvalidValueError(f"LaserScan.{name}: must be a finite number, got {v!r}")
            for name, v in zip(names, vals):
                object.__setattr__(self, name, float(v))
        if self.range_max <= 0 or not 0 <= self.range_min < self.range_max:
            raise _aahp.InvalidValueError(
                f"LaserScan: need 0 <= range_min < range_max, got {self.range_min!r}, {self.range_max!r}"
            )
        if r.size > 1 and (self.angle_increment == 0 or abs(self.angle_increment) * (r.size - 1) > 2 * math.pi * (1 + FAN_SLACK)):
            raise _aahp.InvalidValueError(
                f"LaserScan: {r.size} rays {self.angle_increment!r} rad apart do not fit in one turn"
            )
        if self.angle_max is not None:
            am = self.angle_max
            if isinstance(am, bool) or not isinstance(am, (int, float, np.floating, np.integer)) or not math.isfinite(am):
                raise _aahp.InvalidValueError(f"LaserScan.angle_max: must be a finite number, got {am!r}")
            last = self.angle_min + (r.size - 1) * self.angle_increment
            if abs(last - am) > 0.5 * abs(self.angle_increment) + 1e-9:
                raise _aahp.InvalidValueError(
                    f"LaserScan: {r.size} ranges from {self.angle_min!r} rad every {self.angle_increment!r} rad "
                    f"end at {last:.6f} rad, not at angle_max {am!r}: the length disagrees with the angles"
                )
            object.__setattr__(self, "angle_max", float(am))
        # The convention's "no return": inf (NaN, beyond range_max or below range_min; a NaN
        # compares false, so it is outside [range_min, range_max) too).
        np.copyto(r, np.inf, where=~((r >= self.range_min) & (r < self.range_max)))
        r.setflags(write=False)
        object.__setattr__(self, "ranges", r)

    @property
    def fov(self) -> float:
        """Angle (rad) from the first ray to the last."""
        return abs(self.angle_increment) * (self.ranges.size - 1)


@dataclass(frozen=True)
class Command:
    """What one :meth:`Navigator.tick` asks of the base.

    Attributes
    ----------
    v, w : float
        Forward speed (m/s) and yaw rate (rad/s). With ``kinematics="jump"``, the jump's mean
        velocity over one step.
    status : str
        ``"driving"``, ``"recovering"``, ``"reached"`` or ``"stuck"``.
    local_goal : (x, y) or None
        The point the robot drives to.
    reason : str
        Set when stuck: what happened and where.
    pose : (x, y, theta) or None
        ``kinematics="jump"``: the pose the robot is placed on.
    decided : bool
        Whether the planner decided at this tick.
    braked : bool
        Whether the collision guard braked (unicycle).
    """

    v: float
    w: float
    status: str
    local_goal: tuple[float, float] | None
    reason: str = ""
    pose: tuple[float, float, float] | None = None
    decided: bool = False
    braked: bool = False
    scan_safety: float = float("nan")
    choice: int = -1


def _resolve(planner: str | Planner) -> Planner:
    if isinstance(planner, Planner):
        return planner
    if isinstance(planner, str):
        return planner_from_name(planner)
    raise _aahp.UnknownMethodError(f"planner must be a name or a planner object, got {type(planner).__name__}")


class Navigator:
    """The robot side of an episode around one planner.

    Parameters
    ----------
    scenario : Scenario
        The robot (radius, lidar, limits, ``kinematics``), the goal, and the map the A*
        reference path is planned on (map-less: a Scenario whose world has no obstacles).
    planner : str or Planner
        As :func:`aahp.simulate`.
    path : array_like (M, 2), optional
        A global plan to follow instead of the planner's own A* path on the scenario's map (for
        example Nav2's ``/plan``), for the planners that follow a reference path (AAHP, the A*
        baselines); ignored by the others. :meth:`follow` replaces it later.
    tracker : dict, optional
        Parameters of the scan tracker by name over the scenario's (``ScanTracker.defaults()``
        lists them: ``noise``, ``moving_chi2``, ``min_hits``, ...), for tuning it on a robot or in
        a study. An unknown name raises :class:`aahp.UnknownMethodError`, a bad value
        :class:`aahp.InvalidValueError`.

    Notes
    -----
    :meth:`tick` decides from the scans it is given (``scenario.sensing`` does not matter on a
    robot); :func:`aahp.simulate` with ``sensing="world"`` gives it the exact world instead.
    """

    def __init__(self, scenario: Scenario, planner: str | Planner = "aahp", path: Any = None,
                 tracker: dict[str, float] | None = None) -> None:
        if not isinstance(scenario, Scenario):
            raise _aahp.ScenarioError(f"scenario: expected an aahp.Scenario, got {type(scenario).__name__}")
        sc = scenario
        self.scenario = sc
        self.planner = _resolve(planner)
        follows = self.planner.uses_astar
        self.reference = _path(path) if path is not None and follows else self.planner.reference_path(sc)
        self._planner_core = self.planner.build(sc, self.reference)
        self.is_apf = isinstance(self.planner, APF)
        #: Whether :meth:`last_decision` has candidates to show (the core's planners).
        self.records = isinstance(self._planner_core, _aahp.Planner)
        self.step_time = sc.step / sc.robot_speed
        self.period = 1.0 / sc.control_rate
        unicycle = sc.kinematics == "unicycle"
        if not isinstance(self._planner_core, _aahp.Planner):
            # A policy with a decision core of its own (ORCA as the robot's policy).
            self._core: Any = _PolicyNavigator(self._planner_core, sc, self.step_time)
        else:
            self._core = _aahp.Navigator(
                self._planner_core,
                sc.goal,
                sc.kinematics,
                sc.robot_speed,
                (sc.robot_speed, sc.max_yaw_rate, sc.max_accel, sc.max_yaw_accel, self.period),
                (float(MOTION["rotate_threshold"]), float(MOTION["rotate_gain"])),
                REDECIDE * sc.step,
                TRACKING_MARGIN * sc.robot_radius if unicycle else 0.0,
                sc.tolerance,
                min(sc.tolerance, 0.25 * sc.robot_radius),
                (sc.recovery_mode == "rotate", sc.recovery_turn, sc.recovery_turns),
                (self.step_time, sc.dwell),
                sc.margin,
            )
        self.horizon = self.step_time + sc.dwell
        self._reference = self.reference
        if isinstance(self._core, _aahp.Navigator):
            self._core.set_senses(*_senses(sc, self.reference is not None, self.horizon, tracker))

    @property
    def replans(self) -> int:
        """How often the reference path was re-planned."""
        return int(getattr(self._core, "replans", 0))

    @property
    def is_policy(self) -> bool:
        """Whether the planner is a policy with a decision core of its own (``aahp.ORCA``), which
        takes the movers as they move now rather than the planners' predictions."""
        return isinstance(self._core, _PolicyNavigator)

    @property
    def perceived(self) -> np.ndarray:
        """The moving discs ``(k, 6)`` (``cx, cy, vx, vy, radius, growth``) that the last scan's
        perception gave the planner: the tracked movers that are not static, and their wall
        images; empty without a tracker."""
        get = getattr(self._core, "perceived", None)
        return np.asarray(get()) if get is not None else np.zeros((0, 6))

    @property
    def tracks(self) -> bool:
        """Whether the scans feed the tracker of moving obstacles (``predict`` "auto" or
        "linear")."""
        return bool(getattr(self._core, "tracks", False))

    @property
    def remembers(self) -> bool:
        """Whether the scans feed the memory that re-plans the reference path
        (``replan="blocked"``, for a planner that follows one)."""
        return bool(getattr(self._core, "remembers", False))

    @property
    def current_reference(self) -> np.ndarray | None:
        """The reference path ``(M, 2)`` being followed (after re-plans and :meth:`follow`), or
        None for a planner that follows none."""
        if self._reference is None:
            return None
        if isinstance(self._core, _aahp.Navigator):
            ref = self._core.reference()
            return None if ref is None else np.asarray(ref)
        return self._reference

    @property
    def recoveries(self) -> int:
        """Recoveries so far (moves all round, evasive moves, turns in place)."""
        return int(self._core.recoveries)

    def follow(self, path: Any) -> None:
        """Follow ``path`` (M, 2), a new global plan, from the next tick on (no effect for a
        planner that follows no reference path).

        Raises
        ------
        ShapeError
            For anything but a finite (M, 2) array with M >= 1.
        """
        ref = _path(path)
        if self._reference is None:
            return
        self._core.set_reference(ref)
        self._reference = ref

    def imaged(self, discs: np.ndarray | None) -> np.ndarray | None:
        """Moving discs plus their mirror images in the mapped walls their course meets
        (``predict="auto"`` or ``"orca"``)."""
        if discs is None or not len(discs) or self.scenario.predict not in ("auto", "orca"):
            return discs
        return wall_images(self.scenario.world, discs, self.horizon)

    def tick(
        self,
        t: float,
        pose: tuple[float, float, float],
        velocity: tuple[float, float] = (0.0, 0.0),
        scan: LaserScan | None = None,
    ) -> Command:
        """One control tick.

        Parameters
        ----------
        t : float
            Time (s), never decreasing.
        pose : (x, y, theta)
            The robot's pose in the map frame.
        velocity : (v, w)
            Its velocity (odometry).
        scan : LaserScan, optional
            A new scan, or None between scans (unicycle kinematics keep tracking the last
            choice; jump kinematics need a scan every tick).

        Returns
        -------
        Command

        Raises
        ------
        InvalidValueError
            For a non-finite time, pose or velocity, time going backwards, a scan the core
            rejects, or jump kinematics without a scan.
        """
        if scan is not None and not isinstance(scan, LaserScan):
            raise _aahp.InvalidValueError(f"scan: expected an aahp.LaserScan or None, got {type(scan).__name__}")
        x, y, th = _pose(pose)
        v, w = _pair(velocity, "velocity")
        if scan is None:
            return self._tick(t, (x, y, th), (v, w))
        if not isinstance(self._core, _aahp.Navigator):
            return self._tick(t, (x, y, th), (v, w), ranges=scan.ranges)
        out = self._core.tick_scan(t, (x, y, th), (v, w), scan.ranges, scan.angle_min, scan.angle_increment,
                                   scan.range_max)
        return Command(*out[:4], out[5], out[4], *out[6:])

    def perceive(self, t: float, pose: tuple[float, float, float], ranges: np.ndarray, fov: float) -> np.ndarray:
        """Perception and memory for one scan whose ``ranges`` spread over ``fov`` centred on the
        heading (the core's ``Navigator::perceive``): the tracked moving discs ``(k, 6)`` (with
        wall images); the reference path is re-planned when what the scans have shown blocks it."""
        return self._core.perceive(float(t), pose, np.ascontiguousarray(ranges, dtype=np.float64), float(fov))

    def observe(self, t: float, pose: tuple[float, float, float], ranges: np.ndarray, fov: float) -> None:
        """A scan between two decisions (the lidar's rate is higher than the decision rate):
        the tracker takes it too."""
        self._core.observe(float(t), pose, np.ascontiguousarray(ranges, dtype=np.float64), float(fov))

    def _tick(self, t: float, pose: tuple[float, float, float], velocity: tuple[float, float], **view: Any) -> Command:
        v, w, status, goal, jump, reason, decided, braked, safety, choice = self._core.tick(t, pose, velocity, **view)
        return Command(v, w, status, goal, reason, jump, decided, braked, safety, choice)

    def last_decision(self) -> tuple[Any, ...]:
        """The planner's last decision: candidates, feasibility, objectives, local winners,
        reference point, global objectives (as ``_aahp.Planner.last_decision``)."""
        return tuple(self._core.last_decision())


class _PolicyNavigator:
    """The navigator's interface over a policy whose decision core is not the core's planner
    (``aahp.ORCA``): jump kinematics, exact world only; the goal checker as the core's (onto the
    goal when within tolerance and clear), the policy's move otherwise."""

    def __init__(self, policy: Any, sc: Scenario, step_time: float) -> None:
        if sc.kinematics != "jump":
            raise _aahp.ScenarioError(f"this policy moves holonomically: it needs kinematics='jump', got {sc.kinematics!r}")
        self.policy, self.sc, self.step_time = policy, sc, step_time
        self.recoveries = 0
        self._last_t: float | None = None

    def tick(self, t: float, pose: tuple[float, float, float], velocity: tuple[float, float], scene: Any = None,
             exact: bool = False, movers: np.ndarray | None = None, **scan: Any) -> tuple[Any, ...]:
        if scan.get("ranges") is not None or (scene is None and not exact):
            raise _aahp.InvalidValueError("this policy needs the movers' positions and velocities: use sensing='world'")
        if not math.isfinite(t) or (self._last_t is not None and t < self._last_t):
            raise _aahp.InvalidValueError(f"time must be finite and never decrease, got {t!r}")
        self._last_t = t
        x, y, th = pose
        gx, gy = self.sc.goal
        dg = math.hypot(gx - x, gy - y)
        if dg == 0.0:
            return (0.0, 0.0, "reached", None, None, "", False, False, float("nan"), -1)
        world = scene if scene is not None else self.sc.world
        if dg <= self.sc.tolerance and float(world.segment_clearance((x, y), (gx, gy))) > self.sc.robot_radius:
            to = (gx, gy, math.atan2(gy - y, gx - x))
            return (self.sc.robot_speed, 0.0, "driving", (gx, gy), to, "", False, False, float("nan"), -1)
        status, nx, ny, nth, safety, choice = self.policy.step(x, y, th, scene, movers, (self.step_time, self.sc.dwell))
        if status == "stuck":
            reason = f"no move at {x:.2f}, {y:.2f}"
            return (0.0, 0.0, "stuck", None, None, reason, True, False, float("nan"), -1)
        v = math.hypot(nx - x, ny - y) / self.step_time
        return (v, 0.0, "driving", (nx, ny), (nx, ny, nth), "", True, False, safety, choice)

    def set_reference(self, points: Any) -> None:
        self.policy.set_reference(points)

    def last_decision(self) -> tuple[Any, ...]:
        raise _aahp.InvalidValueError("this policy records no candidates")


#: Fewest ticks between two re-plans, and the seconds a sensed cell is kept after it was last
#: seen (``aahp.replan.Replanner``'s defaults).
REPLAN_INTERVAL = 3
REPLAN_MEMORY = 30.0


def _senses(sc: Scenario, follows: bool, horizon: float, params: dict[str, float] | None = None) -> tuple[Any, ...]:
    """The arguments of the core navigator's ``set_senses`` for ``sc``: the tracker with
    ``predict`` "auto" or "linear" (wall images with "auto", over ``horizon``), the memory and
    re-plan with ``replan="blocked"`` for a planner that follows a reference path. The same
    parameters as :class:`aahp.tracking.ScanTracker` and :class:`aahp.replan.Replanner`;
    ``params`` overrides the tracker's by name."""
    fov, rays = float(sc.lidar[0]), int(sc.lidar[1])
    tracker = None
    if sc.predict in ("auto", "linear", "orca"):
        g = sc.track_growth
        tracker = {"tolerance": scan_tolerance(sc), "growth": math.nan if g is None else float(g)}
        for k, v in (params or {}).items():
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise _aahp.InvalidValueError(f"tracker parameter {k!r}: expected a number, got {v!r}")
            tracker[str(k)] = float(v)
    images = float(horizon) if sc.predict in ("auto", "orca") else None
    replan = grid = None
    if sc.replan == "blocked" and follows:
        res, margin = sc.astar_grid
        r = float(sc.robot_radius)
        ox, oy = sc.world.origin
        replan = (float(res), (float(ox), float(oy)), max(0.75 * res, 1e-6), 2.0 * r, r + margin,
                  float(sc.sensor_range), REPLAN_MEMORY, REPLAN_INTERVAL, float(margin), bool(sc.astar_shortcut), r)
        grid = grid_arg(sc.world)
    return (tracker, images, replan, float(sc.sensor_range), fov, rays, grid)


def _path(p: Any) -> np.ndarray:
    try:
        ref = np.array(p, dtype=np.float64, order="C")
    except (TypeError, ValueError):
        raise _aahp.ShapeError(f"path: expected an (M, 2) array of points, got {p!r}") from None
    if ref.ndim != 2 or ref.shape[1] != 2 or len(ref) == 0 or not np.isfinite(ref).all():
        raise _aahp.ShapeError(f"path: expected a finite (M, 2) array with M >= 1, got shape {ref.shape}")
    return ref


def _pose(p: Any) -> tuple[float, float, float]:
    try:
        x, y, th = (float(v) for v in p)
    except (TypeError, ValueError):
        raise _aahp.InvalidValueError(f"pose: expected (x, y, theta), got {p!r}") from None
    if not all(math.isfinite(v) for v in (x, y, th)):
        raise _aahp.InvalidValueError(f"pose: must be finite, got {p!r}")
    return x, y, th


def _pair(p: Any, name: str) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in p)
    except (TypeError, ValueError):
        raise _aahp.InvalidValueError(f"{name}: expected (v, w), got {p!r}") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise _aahp.InvalidValueError(f"{name}: must be finite, got {p!r}")
    return a, b


__all__ = ["REDECIDE", "STATUSES", "TRACKING_MARGIN", "Command", "LaserScan", "Navigator"]
