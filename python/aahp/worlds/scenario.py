"""Scenarios: a world, a start pose, a goal and the robot, sensor and planning parameters.

The paper's three scenarios ship as TOML files inside the package (``aahp/scenarios/*.toml``);
``aahp.scenario(name)`` loads one, ``aahp.load_scenario(path)`` loads a user's file of the same
format, and ``aahp.Scenario(world=..., start=..., goal=...)`` builds one in code. Every field has a
documented default (see ``docs/scenarios.md``); invalid values raise :class:`aahp.ScenarioError`
naming the field.

>>> import aahp
>>> sc = aahp.scenario("four_obstacles")
>>> sc.start[:2], sc.goal
((5.0, 5.0), (155.0, 155.0))
"""

from __future__ import annotations

import math
import numbers
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, cast

import numpy as np

from aahp import _aahp
from aahp.worlds.world import Circle, Polygon, Rect, World

SCENARIO_NAMES = ("four_obstacles", "nine_obstacles", "factory", "factory_workers", "corridor_crossing")

#: The core's defaults (one source of truth: ``aahp-core``), read through the binding.
DEFAULTS: dict[str, dict[str, Any]] = _aahp.defaults()
_S, _A, _E = DEFAULTS["sensor"], DEFAULTS["astar"], DEFAULTS["episode"]
#: The core's unicycle limits and tracking law (``aahp_core::motion``).
MOTION: dict[str, float] = _aahp.motion_defaults()

SENSING = ("world", "scan")
RECOVERY = ("auto", "none", "rotate")
REPLAN = ("never", "blocked")
PREDICT = ("auto", "linear", "none", "orca")
KINEMATICS = ("jump", "unicycle")
#: Most lidar scans the tracker takes per step (``scan_rate`` times the step's duration, capped).
MAX_SCANS_PER_STEP = 64
SAFETY_RATIOS = ("area", "range")


@dataclass(frozen=True)
class Scenario:
    """One navigation task (immutable: use :func:`dataclasses.replace` to derive a variant).

    Defaults come from the Rust core (``aahp.scenario.DEFAULTS``); their reasons are in
    ``docs/planners.md`` and ``docs/scenarios.md``.

    Parameters
    ----------
    world : World
        The map the A* reference path is planned on: border plus obstacles, or an occupancy grid.
    start : (x, y, theta)
        Start pose (m, m, rad). Must lie inside the map with clearance greater than the robot radius.
    goal : (x, y)
        Goal position, same rule.
    name : str
        Display name.
    robot_radius : float, default 1.0
        Radius ``r`` of the disc robot (m).
    sensor_range : float, default 2.0
        Lidar range ``R`` (m): every scan, the eq. 18 safety and the look-ahead use it.
    step_length : float, optional
        Radius of the candidate circle, hence the length of every move (m); default:
        ``sensor_range`` (the paper: "it moves the same distance every step").
    fov : float, default pi
        Forward field of view (rad) of the candidates and of the global stage's scans.
    lidar_fov : float, optional
        Field of view of the robot's own lidar scan; with ``sensing="scan"`` the robot knows only
        what this scan sees. Default: ``fov`` with world sensing (the paper's forward scan), a
        full circle with ``sensing="scan"`` (a robot's 2D lidar; with a forward 180-degree scan
        it cannot see walkers coming from the side: 40% of the corridors of ``docs/dynamic.md``
        ended in a collision). What the scan does not cover is not free: no move ends outside it.
    n_candidates : int, default 73
        Candidates on the candidate circle (2.5 degree spacing over 180 degrees; see
        ``docs/planners.md`` for the measured effect of 19, 37 and 181).
    n_rays : int, default 61
        Rays of one global-stage scan (3 degree spacing over 180 degrees).
    lidar_rays : int, optional
        Rays of the robot's own scan (default: ``n_rays`` with world sensing, 360 with
        ``sensing="scan"``).
    feasibility : {"swept", "ray"}, default "swept"
        A candidate is reachable when the swept disc stays clear ("swept"), or when the ray towards
        it is free and the candidate has clearance ("ray", the paper's reading). Either way the
        loop checks every move against the world.
    safety_ratio : {"area", "range"}, default "area"
        Eq. 18's ``R_avg / R_max``: the free area of the scan, ``mean(r_i**2) / R**2`` (the
        paper's definition), or the mean range ``mean(r_i) / R``.
    sensing : {"world", "scan"}, default "world"
        Decide from the exact world (the paper) or from the robot's simulated lidar scan alone.
    scan_margin : float, optional
        With ``sensing="scan"``, the scan's obstacles are taken this much larger (m): between two
        rays a corner can stand out of the chord linking their hits. Default: half the gap between
        consecutive rays at ``step + 2 r`` (:func:`scan_margin_for`; 0.1 m at the paper's scale,
        6 mm for a 0.2 m robot with 0.5 m steps and a 360-ray lidar). A decision never uses more
        than the robot's own clearance in its scan beyond its radius (a robot already inside the
        margin can still move away).
    predict : {"auto", "linear", "none", "orca"}, default "auto"
        How the planner sees moving obstacles: "auto" gives it each mover as a disc moving at its
        velocity, checked in space and time over the step (exact with ``sensing="world"``,
        tracked from the scans with ``sensing="scan"``; see :mod:`aahp.tracking`), plus the
        disc's mirror image in a mapped wall its course runs into (a mover turns there);
        "linear" the discs alone (straight on, through walls); "none" shows movers only where
        they stand (a purely reactive planner). "orca" is "auto" except that with
        ``sensing="world"`` each reactive mover (a person, ``Mover(policy=...)``) is predicted by
        running ORCA forward on the observed crowd, plus a disc at its current velocity
        (:func:`aahp.crowd.orca_prediction`; the crowd scenario kinds, ``docs/crowds.md``). No
        effect without movers (world sensing) or without unexplained scan hits (scan sensing).
    scan_rate : float, default 10.0
        Hz of the simulated lidar with ``sensing="scan"`` and prediction: the tracker also takes
        the scans between two decisions (taken from the robot's pose along the move), as a
        real robot's tracker runs at its lidar's rate (at most ``MAX_SCANS_PER_STEP`` = 64 scans
        per step). The planner decides once per step.
    track_growth : float or None, default 0.4
        m/s at which a tracked mover's disc grows over the prediction (scan sensing): a walker
        may change course. 0 trusts the tracked velocity exactly. ``None``: each track's own
        velocity uncertainty (two standard deviations of its Kalman filter's velocity, at most
        1 m/s; about 0.45 m/s for a walker tracked for a second, more for one just seen or
        turning), measured worse than the constant (``docs/dynamic.md``, "Static or moving").
        The default is the core tracker's.
    dwell : float, default 2.0
        With ``predict="auto"``: seconds after a step during which the robot, were it to stop at
        the candidate, must stay clear of every predicted mover (keeps it out of an approaching
        walker's way; 0 checks the step alone).
    dwell_go_on : bool, default False
        With a dwell: a candidate is also safe when the robot, instead of stopping there, could
        go on at the step's velocity for the dwell and stay clear of every predicted mover (one
        of the two ways must keep clear of all of them). The crowd kinds set it
        (``docs/crowds.md``, "Going on"). The default is the core's.
    lead_time : float, default 0.0
        With predicted movers: seconds over which the planner's target must be clear of them.
        When driving straight at the target at ``robot_speed`` would meet a predicted mover's
        disc within ``lead_time`` (or before the target), the target is turned about the robot
        onto the nearest heading (of 144 all round) that keeps clear that long: a velocity
        obstacle over ``lead_time`` (Fiorini and Shiller 1998), so AAHP aims past a crowd
        instead of walking at it until the next step is blocked. 0 (the default, the core's):
        off. The crowd kinds and ``rosmap_walkers`` set 3 s (``docs/crowds.md``, "Aiming past the
        crowd"; ``docs/dynamic.md``, "Aiming past the walkers").
    recovery : {"auto", "none", "rotate"}, default "auto"
        When no candidate is feasible: end the episode as ``stuck`` (``"none"``, the paper), or
        recover (``"rotate"``: the best move all round, an evasive move away from tracked movers,
        or a turn in place by ``recovery_turn``, at most ``recovery_turns`` times in a row; see
        ``docs/planners.md``). ``"auto"`` is ``"none"`` in a world without movers (the paper's
        tables) and ``"rotate"`` with movers, where no feasible candidate is a passing state (a
        walker in the way), not the paper's dead end: ending there, 28 of 40 corridors of
        ``docs/dynamic.md`` end ``stuck``. It is ``"rotate"`` too when the robot tracks movers
        from its scans (``sensing="scan"``, ``predict`` not ``"none"``), movers or not: whether
        the world holds any is then not the robot's to know (``docs/dynamic.md``, "Recovery where
        the robot cannot know").
    recovery_turn : float, default pi/4
    recovery_turns : int, default 8
    unknown : sequence of obstacles
        Obstacles that exist in the simulated world but are not on the map A* plans on.
    movers : sequence of Mover
        Moving obstacles (workers, other robots); see :class:`aahp.Mover`.
    robot_speed : float, default 1.0
        m/s: a move of length s takes s / robot_speed seconds (movers move meanwhile); with
        ``kinematics="unicycle"``, the largest forward speed.
    kinematics : {"jump", "unicycle"}, default "jump"
        How the robot moves. "jump" is the paper's model: the robot is placed on the chosen
        point, a turn is instant and a turn in place costs one step's time. "unicycle" drives it
        with velocity commands ``(v, w)`` at ``control_rate``, within ``robot_speed``,
        ``max_yaw_rate``, ``max_accel`` and ``max_yaw_accel`` (the core's tracking law turns
        the planner's chosen point into the command; see ``docs/planners.md``).
    max_yaw_rate : float, default 2.0
        rad/s (unicycle).
    max_accel : float, default 1.0
        m/s^2, forward and braking (unicycle).
    max_yaw_accel : float, default 3.0
        rad/s^2 (unicycle).
    control_rate : float, default 20.0
        Hz: commands per second (unicycle). The planner decides at ``scan_rate`` (the lidar's
        rate) and the controller tracks its last choice in between.
    replan : {"never", "blocked"}, default "never"
        Re-run A* on the map plus the obstacles sensed so far when the reference path is blocked
        by something seen (A*-based planners only).
    stop_on_collision : bool, default True
        End the episode at the first contact (``collision``), or count contacts and go on.
    goal_tolerance : float, optional
        Once the robot is this close to the goal it drives straight onto it when that move is clear
        (default: ``step_length``); "reached" always means the robot stands on the goal.
    max_steps : int, optional
        Step limit (default: 20 times the straight-line distance over ``step_length``, at least 200).
    time_limit : float, optional
        Simulated seconds after which the episode ends as ``max_steps`` (a timeout; CrowdNav's
        25 s); default: none, only the step limit.
    astar_resolution : float, optional
        Cell size (m) of the A* grid. Default: ``min(0.5, robot_radius / 2)``, never finer than
        the map's own cells (occupancy-grid worlds): 0.5 m for the paper's 1 m robot, 0.1 m for a
        0.2 m one (the paper's grid, even at its fallbacks of no margin and half the cell size,
        closes 0.6 m doors that a 0.2 m robot drives through).
    astar_margin : float, optional
        Inflation beyond the robot radius (m) of the A* grid. Default: ``min(0.25,
        robot_radius / 4)`` (0.25 m for the paper's robot). Both are derived once, at
        construction: ``dataclasses.replace(sc, robot_radius=...)`` keeps the values in effect
        unless it also passes ``astar_resolution=None, astar_margin=None``.
    astar_shortcut : bool, default True
        Planners follow the line-of-sight shortcut of the grid path (the "A* Path" row always
        reports the grid path).
    loop_cell : float, optional
        Cell size (m) of the loop detector (default: ``step_length``).
    loop_visits : int, default 10
        The episode ends as ``loop`` when the robot has been in one loop cell more than this often.
    traffic_loops : bool, default False
        Count the entries into a loop cell made while a mover is within lidar range. By default
        they do not count: dodging walkers back and forth is waiting for traffic, not the
        paper's loop (measured in ``docs/dynamic.md``); the step limit still ends a robot that
        never gets through.
    description : str
        Free text.
    paper : dict
        The paper's table for this scenario, ``{method: (distance, heading change, safety)}``
        (``None`` for entries the paper reports as failed or absent), for side-by-side display.
    """

    world: World
    start: tuple[float, float, float]
    goal: tuple[float, float]
    name: str = "custom"
    robot_radius: float = _S["robot_radius"]
    sensor_range: float = _S["sensor_range"]
    step_length: float | None = None
    fov: float = _S["fov"]
    lidar_fov: float | None = None
    n_candidates: int = _S["n_candidates"]
    n_rays: int = _S["n_rays"]
    lidar_rays: int | None = None
    feasibility: str = _S["feasibility"]
    safety_ratio: str = _S["safety_ratio"]
    sensing: str = "world"
    scan_margin: float | None = None
    predict: str = "auto"
    scan_rate: float = 10.0
    track_growth: float | None = _aahp.Perception.defaults()["growth"]
    dwell: float = 2.0
    dwell_go_on: bool = _S["dwell_go_on"]
    lead_time: float = _S["lead_time"]
    recovery: str = "auto"
    recovery_turn: float = _E["recovery_turn"]
    recovery_turns: int = _E["recovery_turns"]
    unknown: tuple[Any, ...] = ()
    movers: tuple[Any, ...] = ()
    robot_speed: float = _E["robot_speed"]
    kinematics: str = "jump"
    max_yaw_rate: float = MOTION["max_yaw_rate"]
    max_accel: float = MOTION["max_accel"]
    max_yaw_accel: float = MOTION["max_yaw_accel"]
    control_rate: float = MOTION["control_rate"]
    replan: str = "never"
    stop_on_collision: bool = True
    goal_tolerance: float | None = None
    max_steps: int | None = None
    time_limit: float | None = None
    astar_resolution: float | None = None  # a float after construction (derived from robot_radius)
    astar_margin: float | None = None  # likewise
    astar_shortcut: bool = _A["shortcut"]
    loop_cell: float | None = None
    loop_visits: int = _E["loop_visits"]
    traffic_loops: bool = False
    description: str = ""
    paper: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def recovery_mode(self) -> str:
        """The recovery in effect: ``recovery``, with ``"auto"`` resolved: ``"rotate"`` with
        movers, or when the robot tracks movers from its scans (``sensing="scan"`` and a
        ``predict`` other than ``"none"``: whether the world holds movers is then not the robot's
        to know); ``"none"`` otherwise."""
        if self.recovery == "auto":
            tracks = self.sensing == "scan" and self.predict != "none"
            return "rotate" if self.movers or tracks else "none"
        return self.recovery

    def __post_init__(self) -> None:
        if not isinstance(self.world, World):
            raise _aahp.ScenarioError(f"world: expected an aahp.World, got {type(self.world).__name__}")
        set_ = object.__setattr__
        set_(self, "start", _tuple("start", self.start, 3))
        set_(self, "goal", _tuple("goal", self.goal, 2))
        _positive("robot_radius", self.robot_radius)
        if self.astar_resolution is None:
            res = min(float(_A["resolution"]), self.robot_radius / 2)
            if self.world.grid is not None:
                res = max(res, float(self.world.grid.resolution))
            set_(self, "astar_resolution", res)
        if self.astar_margin is None:
            set_(self, "astar_margin", min(float(_A["margin"]), self.robot_radius / 4))
        for name in ("sensor_range", "fov", "astar_resolution", "robot_speed", "recovery_turn"):
            _positive(name, getattr(self, name))
        _non_negative("astar_margin", self.astar_margin)
        if self.scan_margin is not None:
            _non_negative("scan_margin", self.scan_margin)
        _non_negative("dwell", self.dwell)
        _non_negative("lead_time", self.lead_time)
        _positive("scan_rate", self.scan_rate)
        for name in ("max_yaw_rate", "max_accel", "max_yaw_accel", "control_rate"):
            _positive(name, getattr(self, name))
        if self.track_growth is not None:
            _non_negative("track_growth", self.track_growth)
        for name in ("goal_tolerance", "loop_cell", "step_length", "lidar_fov", "time_limit"):
            if getattr(self, name) is not None:
                _positive(name, getattr(self, name))
        for name in ("n_candidates", "n_rays", "loop_visits", "recovery_turns"):
            _count(name, getattr(self, name))
        for name in ("max_steps", "lidar_rays"):
            if getattr(self, name) is not None:
                _count(name, getattr(self, name))
        for name, allowed in (
            ("feasibility", ("swept", "ray")),
            ("safety_ratio", SAFETY_RATIOS),
            ("sensing", SENSING),
            ("recovery", RECOVERY),
            ("replan", REPLAN),
            ("predict", PREDICT),
            ("kinematics", KINEMATICS),
        ):
            if getattr(self, name) not in allowed:
                raise _aahp.ScenarioError(f"{name}: must be one of {allowed}, got {getattr(self, name)!r}")
        if not all(isinstance(getattr(self, k), (bool, np.bool_)) for k in ("stop_on_collision", "astar_shortcut", "traffic_loops", "dwell_go_on")):
            raise _aahp.ScenarioError("stop_on_collision, astar_shortcut, traffic_loops and dwell_go_on must be booleans")
        if not isinstance(self.name, str) or not isinstance(self.description, str):
            raise _aahp.ScenarioError("name and description must be strings")
        try:
            _aahp.check_config(
                self._sensor(), self.loop_visits, self.max_steps, self.recovery_turn, self.recovery_turns, self.robot_speed
            )
        except _aahp.AahpError as e:
            raise _aahp.ScenarioError(str(e)) from None
        # A step too small for the map: the A* grid and the loop detector lose their meaning.
        if self.step_length is not None and self.step_length < 0.5 * self.astar_grid[0]:
            raise _aahp.ScenarioError(
                f"step_length: {self.step_length} m is less than half the A* resolution ({self.astar_resolution} m)"
            )
        grid = self.world.grid
        if grid is not None and self.step < 0.5 * float(grid.resolution):
            raise _aahp.ScenarioError(
                f"step_length: {self.step} m is shorter than half a cell of the map ({float(grid.resolution)} m)"
            )
        set_(self, "unknown", _obstacles("unknown", self.unknown))
        set_(self, "movers", _movers(self.movers))
        w, h = self.world.size
        ox, oy = self.world.origin
        for what, p in (("start", self.start), ("goal", self.goal)):
            x, y = p[0], p[1]
            if not (ox < x < ox + w and oy < y < oy + h):
                raise _aahp.ScenarioError(f"{what}: ({x}, {y}) is outside the map [{ox}, {ox + w}] x [{oy}, {oy + h}]")
            c = float(self.world.clearance((x, y)))
            if c <= self.robot_radius:
                raise _aahp.ScenarioError(
                    f"{what}: ({x}, {y}) is in collision (clearance {c:.3f} m <= robot_radius {self.robot_radius} m)"
                )
        if self.unknown:
            truth = _aahp.Scene(self.world._core, [o._flat() for o in self.unknown])
            c = float(truth.clearance(*self.start[:2]))
            if c <= self.robot_radius:
                raise _aahp.ScenarioError(
                    f"start: {self.start[:2]} is in collision with an unknown obstacle (clearance {c:.3f} m)"
                )
        for i, m in enumerate(self.movers):
            d = m.distance_at(0.0, self.start[:2])
            if d <= self.robot_radius:
                raise _aahp.ScenarioError(
                    f"movers[{i}]: overlaps the robot at the start (distance {d:.3f} m <= robot_radius {self.robot_radius} m)"
                )
        set_(self, "_references", {})
        set_(self, "_truth", None)

    # -- derived values -------------------------------------------------------------------------

    @property
    def astar_grid(self) -> tuple[float, float]:
        """The A* grid in effect: ``(astar_resolution, astar_margin)``, defaults derived."""
        return cast(float, self.astar_resolution), cast(float, self.astar_margin)

    @property
    def step(self) -> float:
        """The step length in effect (m)."""
        return self.sensor_range if self.step_length is None else float(self.step_length)

    @property
    def margin(self) -> float:
        """The scan margin in effect (m): by default half the gap between two consecutive rays at
        the farthest distance a candidate's queries reach (``step + 2 r``), the most a corner can
        stand out of the chord linking their hits."""
        if self.scan_margin is not None:
            return float(self.scan_margin)
        fov, rays = self.lidar
        return scan_margin_for(fov, rays, self.step, self.robot_radius)

    @property
    def lidar(self) -> tuple[float, int]:
        """The robot's own scan in effect: ``(field of view (rad), rays)``."""
        scan = self.sensing == "scan"
        fov = (2 * math.pi if scan else self.fov) if self.lidar_fov is None else self.lidar_fov
        rays = (360 if scan else self.n_rays) if self.lidar_rays is None else self.lidar_rays
        return float(fov), int(rays)

    @property
    def tolerance(self) -> float:
        """The goal tolerance in effect (m)."""
        return self.step if self.goal_tolerance is None else float(self.goal_tolerance)

    @property
    def step_limit(self) -> int:
        """The step limit in effect."""
        if self.max_steps is not None:
            return int(self.max_steps)
        return int(_aahp.step_limit(math.dist(self.start[:2], self.goal), self.step))

    @property
    def dynamic(self) -> bool:
        """Whether the world differs from the map (unknown obstacles or movers)."""
        return bool(self.unknown or self.movers)

    @classmethod
    def for_robot(
        cls,
        world: World,
        start: Any,
        goal: Any,
        *,
        radius: float,
        lidar_range: float,
        step_length: float | None = None,
        **fields: Any,
    ) -> Scenario:
        """A scenario scaled to a real robot from two numbers: its radius and its lidar's range.

        Derived (each can be overridden through ``fields``):

        - ``step_length``: ``max(2 * radius, lidar_range / 7)`` capped at ``lidar_range``
          (0.5 m for a 0.2 m robot with a 3.5 m lidar);
        - ``astar_resolution`` and ``astar_margin``: the defaults of any scenario (``radius / 2``,
          never finer than the map's own cells, and ``radius / 4``, for a radius up to 1 m);
        - ``loop_cell``: the step; ``goal_tolerance``: the step;
        - ``recovery="rotate"`` and a 360-degree lidar (``lidar_fov=2*pi``, one ray per degree).

        >>> import aahp
        >>> w = aahp.World(size=(10, 6), obstacles=[aahp.Rect(4, 0, 5, 4)])
        >>> sc = aahp.Scenario.for_robot(w, (1, 1, 0), (9, 1), radius=0.2, lidar_range=3.5)
        >>> sc.step, sc.astar_resolution
        (0.5, 0.1)
        """
        _positive("radius", radius)
        _positive("lidar_range", lidar_range)
        r, lr = float(radius), float(lidar_range)
        step = min(max(2 * r, lr / 7), lr) if step_length is None else step_length
        kw: dict[str, Any] = dict(
            robot_radius=r,
            sensor_range=lr,
            step_length=step,
            loop_cell=step if isinstance(step, (int, float)) else None,
            recovery="rotate",
            lidar_fov=2 * math.pi,
            lidar_rays=360,
        )
        kw.update(fields)
        return cls(world=world, start=start, goal=goal, **kw)

    def reference_path(self, margin: float | None = None) -> Any:
        """The A* reference path on the map (cached): an object with ``grid_path`` (the A* grid
        path, start and goal included), ``grid_length``, ``path`` (what the planners follow) and
        ``length``.

        ``margin`` overrides ``astar_margin`` (the inflation beyond the robot radius).

        Raises
        ------
        UnreachableError
            When the goal cannot be reached on the inflated A* grid.
        """
        res, default_margin = self.astar_grid
        m = float(default_margin if margin is None else margin)
        cache: dict[float, _Reference] = self._references  # type: ignore[attr-defined]
        if m not in cache:
            ref = _aahp.plan_reference_path(
                self._world_core(),
                self.start[:2],
                self.goal,
                self.robot_radius,
                res,
                m,
                self.astar_shortcut,
            )
            if ref is None:
                raise _aahp.UnreachableError(
                    f"goal: {self.goal} is unreachable from start {self.start[:2]} on the A* grid "
                    f"(resolution {self.astar_resolution} m, inflation {self.robot_radius + m} m)"
                )
            cache[m] = _Reference(*ref)
        return cache[m]

    def _sensor(self) -> tuple[float, float, float, float, float, int, int, int, str, str, bool, float]:
        lidar_fov, lidar_rays = self.lidar
        return (
            float(self.robot_radius),
            float(self.sensor_range),
            float(self.step),
            float(self.fov),
            lidar_fov,
            int(self.n_candidates),
            int(self.n_rays),
            lidar_rays,
            self.feasibility,
            self.safety_ratio,
            bool(self.dwell_go_on),
            float(self.lead_time),
        )

    def _world_core(self) -> Any:
        return self.world._core

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_truth"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        for k, v in state.items():
            object.__setattr__(self, k, v)


@dataclass(frozen=True)
class _Reference:
    grid_path: np.ndarray
    grid_length: float
    path: np.ndarray
    length: float


def _tuple(name: str, v: Any, n: int) -> tuple[float, ...]:
    try:
        t = tuple(float(x) for x in v)
    except (TypeError, ValueError):
        raise _aahp.ScenarioError(f"{name}: expected {n} numbers, got {v!r}") from None
    if len(t) != n or not all(math.isfinite(x) for x in t):
        raise _aahp.ScenarioError(f"{name}: expected {n} finite numbers, got {v!r}")
    return t


def scan_margin_for(fov: float, n_rays: int, step: float, radius: float) -> float:
    """The default scan margin (m): half the gap between consecutive rays at ``step + 2 radius``.

    >>> round(scan_margin_for(math.pi, 61, 2.0, 1.0), 4)
    0.1047
    """
    return scan_margin_at(fov / max(n_rays - 1, 1), step, radius)


def scan_margin_at(spacing: float, step: float, radius: float) -> float:
    """Half the gap between two rays ``spacing`` rad apart at ``step + 2 radius`` (m).

    >>> round(scan_margin_at(math.pi / 180, 0.5, 0.2), 5)
    0.00785
    """
    return 0.5 * abs(spacing) * (step + 2 * radius)


def _finite(v: Any) -> bool:
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


def _positive(name: str, v: Any) -> None:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Real) or not _finite(v) or v <= 0:
        raise _aahp.ScenarioError(f"{name}: must be a finite number > 0, got {v!r}")


def _non_negative(name: str, v: Any) -> None:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Real) or not _finite(v) or v < 0:
        raise _aahp.ScenarioError(f"{name}: must be a finite number >= 0, got {v!r}")


def _count(name: str, v: Any) -> None:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or v < 1:
        raise _aahp.ScenarioError(f"{name}: must be an integer >= 1, got {v!r}")
    if v >= 2**63:
        raise _aahp.ScenarioError(f"{name}: {v} is more than the limit of 2**63 - 1")


def _obstacles(name: str, v: Any) -> tuple[Any, ...]:
    try:
        items = tuple(v)
    except TypeError:
        raise _aahp.ScenarioError(f"{name}: expected a sequence of aahp.Rect, Circle or Polygon, got {v!r}") from None
    for i, o in enumerate(items):
        if not isinstance(o, (Rect, Circle, Polygon)):
            raise _aahp.ScenarioError(f"{name}[{i}]: expected an aahp.Rect, Circle or Polygon, got {type(o).__name__}")
    return items


def _movers(v: Any) -> tuple[Any, ...]:
    from aahp.worlds.dynamic import Mover

    try:
        items = tuple(v)
    except TypeError:
        raise _aahp.ScenarioError(f"movers: expected a sequence of aahp.Mover, got {v!r}") from None
    for i, m in enumerate(items):
        if not isinstance(m, Mover):
            raise _aahp.ScenarioError(f"movers[{i}]: expected an aahp.Mover, got {type(m).__name__}")
    return items


# -- TOML -------------------------------------------------------------------------------------------

_SECTIONS: dict[str, dict[str, str]] = {
    "robot": {
        "radius": "robot_radius",
        "speed": "robot_speed",
        "step": "step_length",
        "kinematics": "kinematics",
        "max_yaw_rate": "max_yaw_rate",
        "max_accel": "max_accel",
        "max_yaw_accel": "max_yaw_accel",
        "control_rate": "control_rate",
    },
    "sensor": {
        "range": "sensor_range",
        "fov": "fov",
        "lidar_fov": "lidar_fov",
        "n_candidates": "n_candidates",
        "n_rays": "n_rays",
        "lidar_rays": "lidar_rays",
        "feasibility": "feasibility",
        "safety_ratio": "safety_ratio",
        "sensing": "sensing",
        "scan_margin": "scan_margin",
        "predict": "predict",
        "scan_rate": "scan_rate",
        "track_growth": "track_growth",
        "dwell": "dwell",
        "dwell_go_on": "dwell_go_on",
        "lead_time": "lead_time",
    },
    "simulation": {
        "goal_tolerance": "goal_tolerance",
        "max_steps": "max_steps",
        "time_limit": "time_limit",
        "loop_cell": "loop_cell",
        "loop_visits": "loop_visits",
        "traffic_loops": "traffic_loops",
        "recovery": "recovery",
        "recovery_turn": "recovery_turn",
        "recovery_turns": "recovery_turns",
        "replan": "replan",
        "stop_on_collision": "stop_on_collision",
    },
    "astar": {"resolution": "astar_resolution", "margin": "astar_margin", "shortcut": "astar_shortcut"},
}
_TOP = {"name", "description", "start", "goal", "world", "map", "unknown", "movers", "paper", *_SECTIONS}
_WORLD = {"size", "origin", "rects", "circles", "polygons"}
_MAP = {"file", "cell_size"}


def _shapes(d: dict[str, Any], where: str) -> list[Any]:
    obstacles: list[Any] = []
    try:
        obstacles += [Rect(*r) for r in d.get("rects", [])]
        obstacles += [Circle(*c) for c in d.get("circles", [])]
        obstacles += [Polygon(p) for p in d.get("polygons", [])]
    except (TypeError, _aahp.AahpError) as e:
        raise _aahp.ScenarioError(f"{where}malformed obstacle ({e})") from None
    return obstacles


def _map_world(md: Any, source: str) -> World:
    """The world of a ``[map]`` table: ``file`` (a ROS YAML, MovingAI ``.map`` or image, relative
    to the scenario file) and, for MovingAI maps, ``cell_size``."""
    where = f"{source}: map: "
    if not isinstance(md, dict):
        raise _aahp.ScenarioError(f"{where}expected a table")
    bad = set(md) - _MAP
    if bad:
        raise _aahp.ScenarioError(f"{where}unknown key(s) {sorted(bad)}; known: {sorted(_MAP)}")
    if "file" not in md or not isinstance(md["file"], str):
        raise _aahp.ScenarioError(f"{where}needs 'file', the path of a map file")
    path = Path(md["file"])
    if not path.is_absolute():
        path = Path(source).parent / path
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml"):
        return World.from_ros_map(path)
    if suffix == ".map":
        return World.from_movingai(path, cell_size=float(md.get("cell_size", 1.0)))
    raise _aahp.ScenarioError(f"{where}{path}: expected a ROS map YAML (.yaml) or a MovingAI map (.map)")


def scenario_from_dict(data: dict[str, Any], source: str = "<dict>") -> Scenario:
    """Build a scenario from the parsed TOML structure (see ``docs/scenarios.md``)."""
    where = f"{source}: "
    extra = set(data) - _TOP
    if extra:
        raise _aahp.ScenarioError(f"{where}unknown key(s) {sorted(extra)}; known: {sorted(_TOP)}")
    for key in ("start", "goal"):
        if key not in data:
            raise _aahp.ScenarioError(f"{where}missing required key {key!r}")
    if ("world" in data) == ("map" in data):
        raise _aahp.ScenarioError(f"{where}needs exactly one of a [world] table (shapes) or a [map] table (a map file)")
    if "map" in data:
        try:
            world = _map_world(data["map"], source)
        except _aahp.MapFormatError:
            raise
        except _aahp.AahpError as e:
            raise _aahp.ScenarioError(f"{where}map: {e}") from None
    else:
        wd = data["world"]
        if not isinstance(wd, dict):
            raise _aahp.ScenarioError(f"{where}world: expected a table")
        bad = set(wd) - _WORLD
        if bad:
            raise _aahp.ScenarioError(f"{where}world: unknown key(s) {sorted(bad)}; known: {sorted(_WORLD)}")
        if "size" not in wd:
            raise _aahp.ScenarioError(f"{where}world: missing required key 'size'")
        obstacles = _shapes(wd, f"{where}world: ")
        try:
            world = World(size=tuple(wd["size"]), origin=tuple(wd.get("origin", (0.0, 0.0))), obstacles=obstacles)
        except (TypeError, _aahp.AahpError) as e:
            raise _aahp.ScenarioError(f"{where}world: {e}") from None
    unknown: list[Any] = []
    if "unknown" in data:
        ud = data["unknown"]
        if not isinstance(ud, dict) or set(ud) - {"rects", "circles", "polygons"}:
            raise _aahp.ScenarioError(f"{where}unknown: expected a table of rects, circles, polygons")
        unknown = _shapes(ud, f"{where}unknown: ")
    from aahp.worlds.dynamic import movers_from_dicts

    movers = movers_from_dicts(data.get("movers", []), source) if "movers" in data else ()
    kwargs: dict[str, Any] = {}
    for section, mapping in _SECTIONS.items():
        sd = data.get(section, {})
        if not isinstance(sd, dict):
            raise _aahp.ScenarioError(f"{where}{section}: expected a table")
        bad = set(sd) - set(mapping)
        if bad:
            raise _aahp.ScenarioError(f"{where}{section}: unknown key(s) {sorted(bad)}; known: {sorted(mapping)}")
        for key, attr in mapping.items():
            if key in sd:
                kwargs[attr] = sd[key]
    paper = {k: (tuple(v) if isinstance(v, list) and v else None) for k, v in data.get("paper", {}).items()}
    try:
        return Scenario(
            world=world,
            start=data["start"],
            goal=data["goal"],
            name=data.get("name", Path(source).stem),
            description=data.get("description", ""),
            paper=paper,
            unknown=tuple(unknown),
            movers=movers,
            **kwargs,
        )
    except _aahp.ScenarioError as e:
        raise _aahp.ScenarioError(f"{where}{e}") from None


def load_scenario(path: str | Path) -> Scenario:
    """Load a scenario from a TOML file.

    Raises
    ------
    ScenarioError
        For a missing file, invalid TOML, unknown keys or invalid values (the message names the
        file and the field).
    """
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except OSError as e:
        raise _aahp.ScenarioError(f"{p}: cannot read scenario file ({e.strerror})") from None
    except tomllib.TOMLDecodeError as e:
        raise _aahp.ScenarioError(f"{p}: invalid TOML ({e})") from None
    return scenario_from_dict(data, str(p))


def scenario(name: str) -> Scenario:
    """One of the shipped scenarios: the paper's ``"four_obstacles"``, ``"nine_obstacles"``,
    ``"factory"``, and the changing worlds ``"factory_workers"`` and ``"corridor_crossing"``.

    >>> scenario("factory").name
    'factory'
    """
    if name not in SCENARIO_NAMES:
        raise _aahp.ScenarioError(f"unknown scenario {name!r}; shipped: {', '.join(SCENARIO_NAMES)}")
    text = resources.files("aahp").joinpath("scenarios", f"{name}.toml").read_text(encoding="utf-8")
    return scenario_from_dict(tomllib.loads(text), f"{name}.toml")


