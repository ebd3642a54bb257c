"""Type stub of the compiled extension ``aahp._aahp`` (the thin PyO3 layer over ``aahp-core``).

Users import the public wrappers from ``aahp``; this module is private. The stub is checked
against the compiled module by ``python -m mypy.stubtest aahp._aahp`` in CI.
"""

import numpy as np
import numpy.typing as npt

# ---- errors -----------------------------------------------------------------------------------

class AahpError(ValueError):
    """Base class of every error aahp raises."""

class InvalidMatrixError(AahpError):
    """A pairwise comparison matrix that is not square, positive, reciprocal or finite."""

class InvalidValueError(AahpError):
    """A NaN, infinite, negative or empty input value."""

class ShapeError(AahpError):
    """An array of the wrong shape, dtype or length."""

class UnknownMethodError(AahpError):
    """A method, mode or planner name that is not known."""

class GeometryError(AahpError):
    """Invalid world geometry (negative radius, degenerate polygon, ...)."""

class GridError(AahpError):
    """An invalid occupancy grid."""

class EndpointError(AahpError):
    """A start or goal outside the map or inside an obstacle."""

class TooLargeError(AahpError):
    """A request that would allocate more than the documented limit."""

class MapFormatError(AahpError):
    """A malformed map file (ROS YAML/PGM, MovingAI .map, PNG)."""

class ScenarioError(AahpError):
    """An invalid scenario: the message names the offending field."""

class UnreachableError(ScenarioError):
    """The goal cannot be reached on the planning grid."""

# ---- ahp --------------------------------------------------------------------------------------

def priority_vector(rm: npt.NDArray[np.float64], method: str) -> npt.NDArray[np.float64]:
    """Weights of a square positive reciprocal matrix (eqs. 1-3); ``method`` "mean" or "eigen"."""

def consistency_ratio(rm: npt.NDArray[np.float64]) -> float:
    """Saaty's consistency ratio of a square positive reciprocal matrix (n <= 15)."""

def full_weight_set() -> npt.NDArray[np.float64]:
    """The 637 weight vectors o / sum(o), o in [1, 9]^3 with gcd 1, lexicographic: (637, 3)."""

def reduced_weight_set(cell: float, min_members: int) -> npt.NDArray[np.float64]:
    """Median-per-cell reduction of the 637 vectors over cells of side ``cell``: (m, 3)."""

def candidate_weights(
    values: npt.NDArray[np.float64], benefit: bool, offset: float, relative: bool, method: str
) -> npt.NDArray[np.float64]:
    """One objective's candidate weights (eqs. 4-6); ``method`` "closed" or "pairwise"."""

def select(w_cand: npt.NDArray[np.float64], w_obj: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
    """Eq. 8: first argmax of ``w_cand (g, 3) @ w_obj (K, 3).T`` per column: (K,) int64."""

# ---- world ------------------------------------------------------------------------------------

from typing import Any, final

@final
class WorldCore:
    """The core world: map bounds and obstacles in one BVH (wrapped by ``aahp.World``)."""

    def __new__(
        cls,
        size: tuple[float, float],
        origin: tuple[float, float],
        obstacles: list[tuple[str, list[float]]],
    ) -> WorldCore:
        """``obstacles``: ``("circle", [cx, cy, r])``, ``("rect", [x0, y0, x1, y1])`` or
        ``("polygon", [x0, y0, x1, y1, ...])``."""
    @staticmethod
    def from_grid(
        occupied: npt.NDArray[np.bool_], resolution: float, origin: tuple[float, float]
    ) -> WorldCore:
        """Occupancy-grid world (row 0 at the bottom); occupied runs merged into rectangles."""
    @property
    def size(self) -> tuple[float, float]:
        """``(w, h)``."""
    @property
    def origin(self) -> tuple[float, float]:
        """Lower-left corner."""
    def obstacles(self) -> list[tuple[str, list[float]]]:
        """The normalised obstacles as ``(kind, flat coordinates)``."""
    def cast_rays(
        self, origin: tuple[float, float], angles: npt.NDArray[np.float64], max_range: float
    ) -> npt.NDArray[np.float64]:
        """Ranges of rays from ``origin`` at ``angles``: (n,)."""
    def scan(
        self, pose: tuple[float, float, float], fov: float, n_rays: int, max_range: float
    ) -> npt.NDArray[np.float64]:
        """``n_rays`` ranges at ``theta - fov/2 + i fov/(n-1)``."""
    def clearance(self, points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Distance to the nearest obstacle or border of (n, 2) points: (n,)."""
    def segment_clearance(
        self, starts: npt.NDArray[np.float64], ends: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """Least clearance along (n, 2) -> (n, 2) segments: (n,)."""
    def shortcut_path(
        self, points: npt.NDArray[np.float64], radius: float
    ) -> npt.NDArray[np.float64]:
        """Greedy line-of-sight shortcut of a (k, 2) polyline."""
    def rasterize(
        self, resolution: float, inflate: float
    ) -> tuple[npt.NDArray[np.bool_], float, tuple[float, float]]:
        """``(occupied (rows, cols), resolution, origin)``: occupied iff clearance <= inflate."""
    def __len__(self) -> int: ...

def wrap_angle(a: float) -> float:
    """Wrap an angle to (-pi, pi]."""

# ---- grid -------------------------------------------------------------------------------------

GRID_MAX_CELLS: int

def astar(
    occupied: npt.NDArray[np.bool_], start: tuple[int, int], goal: tuple[int, int]
) -> tuple[npt.NDArray[np.int64], float] | None:
    """Octile A* (8-connected, no corner cutting) on a bool (rows, cols) array: (path (K, 2), cost) or None."""

def check_grid_shape(rows: int, cols: int) -> None:
    """Raise GridError for an empty shape, TooLargeError above GRID_MAX_CELLS cells."""

# ---- motion -----------------------------------------------------------------------------------

def unicycle_drive(
    pose: tuple[float, float, float],
    velocity: tuple[float, float],
    target: tuple[float, float],
    stop_in: float,
    limits: tuple[float, float, float, float, float],
    track: tuple[float, float],
) -> tuple[tuple[float, float, float], tuple[float, float]]:
    """One control period driving to ``target``: ``((x, y, theta), (v, w))``. ``limits``:
    (max_speed, max_yaw_rate, max_accel, max_yaw_accel, period); ``track``: (rotate_threshold,
    rotate_gain). Raises InvalidValueError for non-finite input or invalid limits."""

def unicycle_turn(
    pose: tuple[float, float, float],
    velocity: tuple[float, float],
    heading: float,
    limits: tuple[float, float, float, float, float],
    track: tuple[float, float],
) -> tuple[tuple[float, float, float], tuple[float, float]]:
    """One control period turning in place towards ``heading``: ``((x, y, theta), (v, w))``."""

def unicycle_integrate(pose: tuple[float, float, float], velocity: tuple[float, float], dt: float) -> tuple[float, float, float]:
    """The pose after holding (v, w) for dt s from pose (the exact arc)."""

@final
class Navigator:
    """The robot side of an episode around a copy of a Planner (aahp_core::navigator)."""

    def __new__(
        cls,
        planner: Planner,
        goal: tuple[float, float],
        kinematics: str,
        speed: float,
        limits: tuple[float, float, float, float, float],
        track: tuple[float, float],
        redecide: float,
        tracking_margin: float,
        goal_tolerance: float,
        arrive: float,
        recovery: tuple[bool, float, int],
        horizon: tuple[float, float],
        scan_margin: float,
        walking_speed: float | None = None,
    ) -> Navigator: ...
    def tick(
        self,
        t: float,
        pose: tuple[float, float, float],
        velocity: tuple[float, float],
        scene: Scene | None = None,
        exact: bool = False,
        ranges: npt.NDArray[np.float64] | None = None,
        angle_min: float = 0.0,
        angle_increment: float = 0.0,
        range_max: float = 0.0,
        movers: npt.NDArray[np.float64] | None = None,
        perceive: float | None = None,
    ) -> tuple[
        float, float, str, tuple[float, float] | None, tuple[float, float, float] | None, str, bool, bool, float, int
    ]:
        """One tick: (v, w, status, local_goal, jump pose, reason, decided, braked, scan_safety, choice);
        with ``ranges`` and ``perceive`` (the centred fan, rad), perception and memory first."""
    def decide_scan(
        self,
        pose: tuple[float, float, float],
        ranges: npt.NDArray[np.float64],
        angle_min: float,
        angle_increment: float,
        range_max: float,
        scan_margin: float,
        horizon: tuple[float, float],
        movers: npt.NDArray[np.float64] | None = None,
    ) -> tuple[
        float, float, str, tuple[float, float] | None, tuple[float, float, float] | None, str, bool, bool, float, int
    ]:
        """One decision from this scan alone, as a jump: no perception, memory or clock."""
    def tick_scan(
        self,
        t: float,
        pose: tuple[float, float, float],
        velocity: tuple[float, float],
        ranges: npt.NDArray[np.float64],
        angle_min: float,
        angle_increment: float,
        range_max: float,
        movers: npt.NDArray[np.float64] | None = None,
    ) -> tuple[
        float, float, str, tuple[float, float] | None, tuple[float, float, float] | None, str, bool, bool, float, int
    ]:
        """One tick from a LaserScan-convention scan: perception, memory and the tick."""
    def set_senses(
        self,
        tracker: dict[str, float] | None,
        images: float | None,
        replan: tuple[float, tuple[float, float], float, float, float, float, float, int, float, bool, float] | None,
        range_max: float,
        fov: float,
        n_rays: int,
        grid: tuple[npt.NDArray[np.bool_], float, tuple[float, float]] | None = None,
    ) -> None:
        """Perception and memory from the scans (tracker, wall images, re-plan)."""
    def perceive(
        self, t: float, pose: tuple[float, float, float], ranges: npt.NDArray[np.float64], fov: float
    ) -> npt.NDArray[np.float64]:
        """Perception and memory for one centred scan; the tracked discs (k, 6)."""
    def observe(
        self, t: float, pose: tuple[float, float, float], ranges: npt.NDArray[np.float64], fov: float
    ) -> None:
        """A scan between two decisions, for the tracker."""
    def perceived(self) -> npt.NDArray[np.float64]:
        """The moving discs (k, 6) the last scan's perception gave the planner."""
    @property
    def replans(self) -> int: ...
    @property
    def tracks(self) -> bool: ...
    @property
    def remembers(self) -> bool: ...
    def reference(self) -> npt.NDArray[np.float64] | None:
        """The reference path (M, 2) being followed, or None."""
    def last_decision(
        self,
    ) -> tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
        npt.NDArray[np.int64],
        tuple[float, float] | None,
        npt.NDArray[np.float64],
    ]:
        """The planner's last decision (as Planner.last_decision)."""
    def set_reference(self, points: npt.NDArray[np.float64]) -> None:
        """Give the planner a new reference path."""
    @property
    def recoveries(self) -> int:
        """Recoveries so far."""
    def reset(self) -> None:
        """Forget the episode."""

def motion_defaults() -> dict[str, float]:
    """The core's unicycle limits (max_speed, max_yaw_rate, max_accel, max_yaw_accel,
    control_rate) and tracking parameters (rotate_threshold, rotate_gain)."""

# ---- planner ----------------------------------------------------------------------------------

# (robot_radius, range, step, fov, lidar_fov, n_candidates, n_rays, lidar_rays, feasibility,
# safety_ratio[, dwell_go_on[, lead_time]]): the last fields are optional (default: the core's).
_SensorArgs = (
    tuple[float, float, float, float, float, int, int, int, str, str]
    | tuple[float, float, float, float, float, int, int, int, str, str, bool]
    | tuple[float, float, float, float, float, int, int, int, str, str, bool, float]
)
_Flat = tuple[str, list[float]]

def defaults() -> dict[str, dict[str, Any]]:
    """The core's defaults of every planner, sensor, A* and episode parameter."""

def check_config(
    sensor: _SensorArgs,
    loop_visits: int,
    max_steps: int | None,
    recovery_turn: float,
    recovery_turns: int,
    robot_speed: float,
) -> None:
    """Validate a sensor configuration and episode rules with the core's rules."""

def step_limit(d: float, step: float) -> int:
    """The default step limit for a straight-line distance ``d`` and step length ``step``."""

@final
class Scene:
    """The static world plus a small dynamic set (unknown obstacles, movers)."""

    def __new__(cls, world: WorldCore, fixed: list[_Flat]) -> Scene: ...
    def set_moving(self, moving: list[_Flat]) -> None:
        """Replace the moving obstacles by their shapes at the current time."""
    def scan(
        self, pose: tuple[float, float, float], fov: float, n_rays: int, max_range: float
    ) -> npt.NDArray[np.float64]:
        """A lidar scan of the union."""
    def clearance(self, x: float, y: float) -> float:
        """Exact clearance of one point from the union."""
    def segment_clearance(self, a: tuple[float, float], b: tuple[float, float]) -> float:
        """Smallest clearance along one segment."""
    def __len__(self) -> int: ...

#: ``(x, y, goal_x, goal_y, radius, speed, policy, sees_robot, via points)`` of one crowd agent.
_AgentSpec = tuple[float, float, float, float, float, float, str, bool, list[tuple[float, float]]]

@final
class Crowd:
    """Reactive walkers (ORCA or social force) among a world's walls, stepped in time
    (``aahp-core``'s ``crowd::Crowd``)."""

    def __new__(cls, world: WorldCore, agents: list[_AgentSpec], time_step: float = 0.25) -> Crowd: ...
    def step(self, dt: float, robot: tuple[float, float, float, float, float] | None = None) -> None:
        """Advance by ``dt`` s (in ``(0, time_step]``); ``robot`` = ``(x, y, vx, vy, radius)``
        during the step, seen by the agents with ``sees_robot``."""
    def positions(self) -> npt.NDArray[np.float64]:
        """The agents' centres, ``(n, 2)``."""
    def velocities(self) -> npt.NDArray[np.float64]:
        """The agents' velocities over the last step, ``(n, 2)``."""
    @property
    def time(self) -> float:
        """Simulated time (s)."""
    def copy(self) -> Crowd:
        """An independent copy."""
    def __len__(self) -> int: ...

@final
class CrowdPredictor:
    """The ORCA rollout prediction of an observed crowd (``aahp-core``'s ``crowd::predict``,
    ``crowd::intent``)."""

    def __new__(cls, world: WorldCore, horizon: float, step: float = ..., growth: float | None = ...,
                current_growth: float | None = ...) -> CrowdPredictor: ...
    def intent(self, history: npt.NDArray[np.float64]) -> tuple[float, float, float, bool]:
        """``(goal_x, goal_y, speed, standing)`` read from a track ``(m, 3)``: t, x, y."""
    def predict(self, humans: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """The planner's discs ``(2k, 6)`` (x, y, vx, vy, radius, growth; rolled out, then at the
        current velocity) of ``humans`` ``(k, 9)``: x, y, vx, vy, radius, goal x, goal y, speed,
        standing."""

@final
class OrcaRobot:
    """ORCA as the robot's policy (``aahp-core``'s ``crowd::orca_velocity``)."""

    def __new__(cls, world: WorldCore, radius: float, speed: float) -> OrcaRobot: ...
    def velocity(
        self,
        position: tuple[float, float],
        velocity: tuple[float, float],
        goal: tuple[float, float],
        others: npt.NDArray[np.float64],
        dt: float,
    ) -> tuple[float, float]:
        """The velocity for the next ``dt`` s among ``others`` ``(k, 5)``: x, y, vx, vy, radius."""

def moving_contact(
    a: tuple[float, float],
    b: tuple[float, float],
    r: float,
    shape: _Flat,
    m0: tuple[float, float],
    m1: tuple[float, float],
) -> bool:
    """Whether a disc moving ``a -> b`` meets ``shape`` translating by ``m0 -> m1``."""

def moving_distance(
    a: tuple[float, float],
    b: tuple[float, float],
    shape: _Flat,
    m0: tuple[float, float],
    m1: tuple[float, float],
) -> float:
    """Smallest distance between a point moving ``a -> b`` and ``shape`` translating meanwhile."""
_CostArgs = tuple[float, float, float, bool]

# ---- nav: perception and memory -----------------------------------------------------------------

@final
class Perception:
    """The moving-obstacle tracker on a map (the core's ``nav::Perception``)."""

    def __new__(
        cls,
        world: WorldCore,
        angle_min: float,
        angle_increment: float,
        n_rays: int,
        range_max: float,
        params: dict[str, float] | None = None,
    ) -> Perception: ...
    @staticmethod
    def defaults() -> dict[str, float | None]:
        """The core's default parameters (``growth`` ``None``: from the covariance)."""
    @property
    def params(self) -> dict[str, float | None]:
        """The parameters in effect."""
    def observe(self, pose: tuple[float, float, float], ranges: npt.NDArray[np.float64], t: float) -> None:
        """Take one scan at time ``t`` from ``pose``."""
    def update(
        self, pose: tuple[float, float, float], ranges: npt.NDArray[np.float64], t: float
    ) -> npt.NDArray[np.float64]:
        """Take the scan of a decision; the moving and unknown tracks as discs ``(k, 6)``."""
    def moving_discs(self) -> npt.NDArray[np.float64]:
        """The moving and unknown tracks as discs ``(k, 6)``."""
    def tracks(self) -> npt.NDArray[np.float64]:
        """Every track ``(k, 10)``: ``cx, cy, vx, vy, radius, sigma_v, velocity_chi2,
        displacement_chi2, moving, static``."""
    def reset(self) -> None:
        """Forget every track."""

@final
class Memory:
    """The memory of sensed obstacles on a map (the core's ``nav::Memory``)."""

    def __new__(
        cls,
        world: WorldCore,
        angle_min: float,
        angle_increment: float,
        n_rays: int,
        range_max: float,
        resolution: float,
        origin: tuple[float, float],
        tolerance: float,
        link: float,
        reach: float,
        lookahead: float,
        memory: float,
    ) -> Memory: ...
    def observe(
        self, pose: tuple[float, float, float], ranges: npt.NDArray[np.float64], t: float
    ) -> npt.NDArray[np.float64]:
        """Record one scan's unexplained hits at ``t``; the chords ``(k, 4)``."""
    def blocked(
        self, path: npt.NDArray[np.float64], pos: tuple[float, float], chords: npt.NDArray[np.float64]
    ) -> bool:
        """Whether the path ``(M, 2)`` ahead of ``pos`` passes within reach of the chords."""
    def forget(self, t: float) -> None:
        """Drop the cells not seen for ``memory`` s before ``t``."""
    def cells(self) -> npt.NDArray[np.int64]:
        """The remembered cells ``(k, 2)`` of ``(i, j)``, sorted."""
    def restart_path(self) -> None:
        """Start the path progress again (after a replan)."""
    def replan(
        self,
        t: float,
        pos: tuple[float, float],
        goal: tuple[float, float],
        radius: float,
        resolution: float,
        margin: float,
        shortcut: bool,
        grid: tuple[npt.NDArray[np.bool_], float, tuple[float, float]] | None = None,
    ) -> npt.NDArray[np.float64] | None:
        """Re-plan on the map plus the remembered cells: the path (M, 2), or None."""
    def world_with_cells(
        self, grid: tuple[npt.NDArray[np.bool_], float, tuple[float, float]] | None = None
    ) -> WorldCore:
        """The map plus the remembered cells (marked in ``grid`` for a grid map)."""

def wall_images(
    world: WorldCore, movers: npt.NDArray[np.float64], horizon: float, min_cos: float = 0.2
) -> npt.NDArray[np.float64]:
    """The discs plus their mirror images in the mapped walls their courses meet, ``(m, 6)``."""

@final
class Planner:
    """The per-step decision core of one planner in one world (built by ``aahp.planners``).

    ``sensor`` is ``(robot_radius, range, step, fov, lidar_fov, n_candidates, n_rays, lidar_rays,
    feasibility, safety_ratio)``; a cost form is
    ``(dist_offset, rot_offset, safety_offset, relative)``.
    """

    @staticmethod
    def ahp(
        world: WorldCore,
        goal: tuple[float, float],
        sensor: _SensorArgs,
        weights: tuple[float, float, float],
        costs: _CostArgs,
        use_astar: bool = False,
        reference: npt.NDArray[np.float64] | None = None,
        lookahead: float | None = None,
    ) -> Planner:
        """Conventional AHP with a fixed weight vector, towards the goal or (``use_astar``) the A*
        look-ahead point."""

    @staticmethod
    def aahp(
        world: WorldCore,
        goal: tuple[float, float],
        sensor: _SensorArgs,
        weight_set: npt.NDArray[np.float64],
        use_astar: bool,
        local_costs: _CostArgs,
        global_weights: tuple[float, float, float],
        global_costs: _CostArgs,
        global_distance: str,
        reference: npt.NDArray[np.float64] | None = None,
        lookahead: float | None = None,
    ) -> Planner:
        """Adaptive AHP."""

    @staticmethod
    def apf(
        world: WorldCore,
        goal: tuple[float, float],
        sensor: _SensorArgs,
        use_astar: bool,
        k_att: float,
        k_rep: float,
        influence: float,
        n_rays: int,
        reference: npt.NDArray[np.float64] | None = None,
        lookahead: float | None = None,
    ) -> Planner:
        """Artificial potential field."""

    @staticmethod
    def dwa(
        world: WorldCore,
        goal: tuple[float, float],
        sensor: _SensorArgs,
        robot_speed: float,
        use_astar: bool,
        reference: npt.NDArray[np.float64] | None = None,
        lookahead: float | None = None,
        v_max: float | None = None,
        w_max: float | None = None,
        acc_v: float | None = None,
        acc_w: float | None = None,
        horizon: float | None = None,
        v_samples: int | None = None,
        w_samples: int | None = None,
        chords_per_period: int | None = None,
        weights: tuple[float, float, float] | None = None,
        period: float | None = None,
        velocity_space: bool = False,
        path_distance: float | None = None,
        path_alignment: float | None = None,
        goal_distance: float | None = None,
        obstacle: float | None = None,
        oscillation: float | None = None,
        forward_point: float | None = None,
        inflation: float | None = None,
        oscillation_time: float | None = None,
    ) -> Planner:
        """The dynamic window approach; every ``None`` takes the core's default for this sensor
        and ``robot_speed`` (``DwaConfig::scaled``, with the velocity-space critics of
        ``DwaConfig::in_velocity_space`` when ``velocity_space``)."""

    @staticmethod
    def pure_pursuit(
        world: WorldCore,
        goal: tuple[float, float],
        sensor: _SensorArgs,
        reference: npt.NDArray[np.float64],
        lookahead: float | None = None,
        max_turn: float | None = None,
    ) -> Planner:
        """Pure pursuit of the A* look-ahead point."""

    def dwa_state(self) -> tuple[tuple[float, float], npt.NDArray[np.float64]] | None:
        """DWA only: the velocity state ``(v, w)`` after the last step and the ``(v, w)`` of each
        sample of its last window, ``(n, 2)`` in ``last_decision`` candidate order; ``None`` for
        other planners."""

    def step(
        self,
        x: float,
        y: float,
        theta: float,
        scene: Scene | None = None,
        movers: npt.NDArray[np.float64] | None = None,
        horizon: tuple[float, float] = ...,
    ) -> tuple[str, float, float, float, float, int]:
        """One decision: ``(status, x, y, theta, scan_safety, choice)``; ``choice`` is -1 without one."""

    def step_recovery(
        self,
        mode: str,
        x: float,
        y: float,
        theta: float,
        scene: Scene | None = None,
        movers: npt.NDArray[np.float64] | None = None,
        horizon: tuple[float, float] = ...,
        ranges: npt.NDArray[np.float64] | None = None,
        angle_min: float = 0.0,
        angle_increment: float = 0.0,
        range_max: float | None = None,
        margin: float = 0.0,
    ) -> tuple[str, float, float, float, float, int]:
        """One recovery decision: ``"all-round"`` candidates or the ``"evade"`` move."""

    def step_scan(
        self,
        x: float,
        y: float,
        theta: float,
        ranges: npt.NDArray[np.float64],
        angle_min: float,
        angle_increment: float,
        range_max: float | None = None,
        margin: float = 0.0,
        movers: npt.NDArray[np.float64] | None = None,
        horizon: tuple[float, float] = ...,
    ) -> tuple[str, float, float, float, float, int]:
        """One decision from one lidar scan alone (``sensor_msgs/LaserScan`` convention)."""

    def set_reference(self, path: npt.NDArray[np.float64]) -> None:
        """Replace the reference path (after a replan)."""

    def last_decision(
        self,
    ) -> tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
        npt.NDArray[np.int64],
        tuple[float, float] | None,
        npt.NDArray[np.float64],
    ]:
        """The last step's candidates, feasibility, objectives, local winners, reference point and
        global objectives."""

    def reset(self) -> None:
        """Restart the reference path tracker (and a DWA robot's velocity state)."""

def plan_reference_path(
    world: WorldCore,
    start: tuple[float, float],
    goal: tuple[float, float],
    radius: float,
    resolution: float,
    margin: float,
    shortcut: bool,
) -> tuple[npt.NDArray[np.float64], float, npt.NDArray[np.float64], float] | None:
    """The A* reference path ``(grid_path, grid_length, path, length)``, or ``None`` when unreachable."""
