"""Planner objects: small strategies that carry their parameters and build the Rust decision core.

Every planner is driven by the one simulation loop in :mod:`aahp.sim`. The string shortcuts
``"aahp"``, ``"aahp-no-astar"``, ``"ahp"``, ``"apf"`` and ``"apf-astar"`` map to the defaults below,
and so do the baselines ``"dwa"`` (the dynamic window approach following the A* path),
``"pure-pursuit"`` (pure pursuit of the A* path) and ``"ahp-astar"`` (AHP with one fixed weight
vector on AAHP's A* target).
Every default the paper leaves open is documented (with its reason and the measured effect of the
alternative) in ``docs/planners.md``.

>>> import aahp
>>> aahp.AAHP().weight_set
'reduced'
>>> aahp.AHP(weights=(0.6, 0.2, 0.2)).weights
(0.6, 0.2, 0.2)
>>> aahp.DWA().use_astar, aahp.PurePursuit().uses_astar
(True, True)
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, Union

import numpy as np

from aahp import _aahp
from aahp.nav.ahp import full_weight_set, reduced_weight_set

if TYPE_CHECKING:
    from aahp.worlds.scenario import Scenario

#: The core's defaults (``aahp-core`` owns them; read through the binding).
_D = _aahp.defaults()
_C, _AA, _APF = _D["costs"], _D["aahp"], _D["apf"]

#: The paper's conventional AHP weight vectors, in (distance, rotation, safety) order.
W_OBJ1 = (0.2, 0.2, 0.6)
W_OBJ2 = (0.2, 0.6, 0.2)
W_OBJ3 = (0.6, 0.2, 0.2)


@dataclass(frozen=True)
class Costs:
    """How objective values become candidate weights (``aahp.ahp.candidate_weights``).

    Parameters
    ----------
    dist_offset : float
        Softening offset of the distance cost, in metres.
    rot_offset : float
        Softening offset of the rotation cost, in radians.
    safety_offset : float
        Offset added to the safety benefit.
    relative : bool
        Shift costs by the candidate set's minimum first (``p = 1/(O - min O + offset)``);
        ``False`` is the paper's literal ``p = 1/(O + offset)``.
    """

    dist_offset: float = _C["dist_offset"]
    rot_offset: float = _C["rot_offset"]
    safety_offset: float = _C["safety_offset"]
    relative: bool = _C["relative"]

    def __post_init__(self) -> None:
        for f in ("dist_offset", "rot_offset", "safety_offset"):
            object.__setattr__(self, f, _real(getattr(self, f), f"Costs.{f}"))
        object.__setattr__(self, "relative", _bool(self.relative, "Costs.relative"))

    def _tuple(self) -> tuple[float, float, float, bool]:
        return (float(self.dist_offset), float(self.rot_offset), float(self.safety_offset), bool(self.relative))


def _real(v: Any, name: str, *, lo: float = 0.0, strict: bool = False) -> float:
    """``v`` as a finite float ``>= lo`` (``> lo`` when ``strict``); anything else is an
    InvalidValueError naming ``name``."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.floating, np.integer)):
        raise _aahp.InvalidValueError(f"{name} must be a real number, got {v!r}")
    try:
        f = float(v)
    except (OverflowError, ValueError):
        raise _aahp.InvalidValueError(f"{name} must be a finite number, got {v!r}") from None
    if not math.isfinite(f) or f < lo or (strict and f <= lo):
        raise _aahp.InvalidValueError(f"{name} must be finite and {'>' if strict else '>='} {lo}, got {v!r}")
    return f


def _opt_real(v: Any, name: str) -> float | None:
    return None if v is None else _real(v, name, strict=True)


def _int(v: Any, name: str, limit: int) -> int:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
        raise _aahp.InvalidValueError(f"{name} must be an integer, got {v!r}")
    if v < 1:
        raise _aahp.InvalidValueError(f"{name} must be at least 1, got {v!r}")
    if v > limit:
        raise _aahp.TooLargeError(f"{name} is {v}, more than the limit of {limit}")
    return int(v)


def _bool(v: Any, name: str) -> bool:
    if not isinstance(v, (bool, np.bool_)):
        raise _aahp.InvalidValueError(f"{name} must be a bool, got {v!r}")
    return bool(v)


def _name(v: Any) -> str:
    if not isinstance(v, str):
        raise _aahp.InvalidValueError(f"name must be a string, got {v!r}")
    return v


def _triple(v: Any, name: str) -> tuple[float, float, float]:
    if isinstance(v, (str, bytes)):
        raise _aahp.InvalidValueError(f"{name} must be 3 numbers, got {v!r}")
    try:
        items = list(v)
    except TypeError:
        raise _aahp.InvalidValueError(f"{name} must be 3 numbers, got {v!r}") from None
    if len(items) != 3:
        raise _aahp.InvalidValueError(f"{name} must have 3 entries, got {v!r}")
    w = tuple(_real(x, name) for x in items)
    if sum(w) <= 0:
        raise _aahp.InvalidValueError(f"{name} must not be all 0, got {v!r}")
    return (w[0], w[1], w[2])


class Planner:
    """Base class of the planner strategies."""

    #: Name of the method, as in the paper's tables.
    name: str = "planner"
    #: Whether the planner needs the A* reference path.
    uses_astar: ClassVar[bool] = False

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> _aahp.Planner:
        """Build the Rust decision core for one episode of ``scenario``."""
        raise NotImplementedError

    def reference_path(self, scenario: Scenario) -> np.ndarray | None:
        """The path this planner follows (the scenario's A* reference), or ``None``."""
        return scenario.reference_path().path if self.uses_astar else None


def _lookahead(value: float | None, scenario: Scenario) -> float:
    """AAHP's look-ahead (default: ``lookahead_ranges`` sensing ranges), shared by the planners
    that follow its A* target."""
    return _AA["lookahead_ranges"] * scenario.sensor_range if value is None else float(value)


@dataclass
class AHP(Planner):
    """Conventional AHP (paper Sec. II-A): one fixed weight vector, distance to the goal.

    With ``use_astar=True`` the distance objective is measured to AAHP's target instead, the
    look-ahead point on the A* path (``"ahp-astar"``): AAHP with its adaptive stages replaced by
    one fixed weight vector, the ablation that shows what *adaptive* adds.

    Parameters
    ----------
    weights : tuple of 3 floats
        ``W_obj`` in (distance, rotation, safety) order; the paper uses ``W_OBJ1``, ``W_OBJ2``,
        ``W_OBJ3``.
    costs : Costs
        Cost form of the candidate weights.
    use_astar : bool
        Measure the distance objective to the A* look-ahead point (as AAHP) instead of the goal.
    lookahead : float, optional
        Distance (m) of that point, as ``AAHP.lookahead`` (default: AAHP's, twice the sensing
        range).

    Examples
    --------
    >>> import aahp
    >>> aahp.simulate(aahp.scenario("four_obstacles"), aahp.AHP(use_astar=True)).outcome
    'reached'
    """

    weights: tuple[float, float, float] = W_OBJ1
    costs: Costs = field(default_factory=lambda: Costs())
    name: str = "AHP"
    use_astar: bool = False
    lookahead: float | None = None

    @property
    def uses_astar(self) -> bool:  # type: ignore[override]
        return self.use_astar

    def __post_init__(self) -> None:
        self.weights = _triple(self.weights, "AHP weights")
        if not isinstance(self.costs, Costs):
            raise _aahp.InvalidValueError(f"costs must be an aahp.Costs, got {self.costs!r}")
        self.name = _name(self.name)

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> _aahp.Planner:
        w = _triple(self.weights, "AHP weights")
        return _aahp.Planner.ahp(
            scenario._world_core(),
            scenario.goal,
            scenario._sensor(),
            w,
            self.costs._tuple(),
            bool(self.use_astar),
            reference,
            _lookahead(self.lookahead, scenario) if self.use_astar else None,
        )


@dataclass
class AAHP(Planner):
    """Adaptive AHP (paper Sec. III): a local stage over a weight set, then a global stage.

    Parameters
    ----------
    weight_set : {"reduced", "full"} or array_like (K, 3)
        The local stage's weight vectors: the 53-vector reduced set, the full 637, or your own.
    use_astar : bool
        Measure the local distance objective to the A* look-ahead point (AAHP, eq. 13) or to the
        goal (``False``: the paper's "AAHP without A*").
    global_weights : tuple of 3 floats
        Weights of the global stage (eqs. 16-18): distance to goal, rotation, scan safety.
    local_costs, global_costs : Costs
        Cost forms of the two stages.
    global_distance : {"path", "euclidean"}
        Eq. 16's distance to the goal: along the A* reference path ("path", the default: from the
        candidate to the look-ahead point plus the path beyond it) or the straight line as printed
        ("euclidean"). Without A* the straight line is always used.
    lookahead : float, optional
        Distance (m) from the robot of the reference point on the A* path (eq. 13's
        ``(x_A*, y_A*)``); default: twice the sensing range (see ``docs/planners.md``: the point
        where the path leaves the sensing circle, at ``R``, makes the robot zig-zag more).
    cell : float
        Cell size of the reduced set.
    """

    weight_set: Union[str, Any] = "reduced"
    use_astar: bool = True
    global_weights: tuple[float, float, float] = _AA["global_weights"]
    local_costs: Costs = field(default_factory=lambda: Costs())
    global_costs: Costs = field(default_factory=lambda: Costs())
    global_distance: str = _AA["global_distance"]
    lookahead: float | None = None
    cell: float = _AA["cell"]
    name: str = "AAHP"

    def __post_init__(self) -> None:
        self.use_astar = _bool(self.use_astar, "use_astar")
        self.global_weights = _triple(self.global_weights, "global_weights")
        for f in ("local_costs", "global_costs"):
            if not isinstance(getattr(self, f), Costs):
                raise _aahp.InvalidValueError(f"{f} must be an aahp.Costs, got {getattr(self, f)!r}")
        if self.global_distance not in ("path", "euclidean"):
            raise _aahp.UnknownMethodError(f"global_distance must be 'path' or 'euclidean', got {self.global_distance!r}")
        self.lookahead = _opt_real(self.lookahead, "lookahead")
        self.cell = _real(self.cell, "cell", strict=True)
        if self.cell > 1:
            raise _aahp.InvalidValueError(f"cell must be in (0, 1], got {self.cell!r}")
        self.name = _name(self.name)
        if not isinstance(self.weight_set, str):
            self.weight_vectors()  # validate now

    @property
    def uses_astar(self) -> bool:  # type: ignore[override]
        return self.use_astar

    def weight_vectors(self) -> np.ndarray:
        """The local stage's weight vectors as a (K, 3) float64 array."""
        if isinstance(self.weight_set, str):
            if self.weight_set == "reduced":
                return reduced_weight_set(self.cell)
            if self.weight_set == "full":
                return full_weight_set()
            raise _aahp.UnknownMethodError(f"weight_set must be 'reduced', 'full' or an array, got {self.weight_set!r}")
        try:
            w = np.ascontiguousarray(self.weight_set, dtype=np.float64)
        except (TypeError, ValueError, OverflowError) as e:
            raise _aahp.ShapeError(f"weight_set must be 'reduced', 'full' or a (K, 3) array of numbers ({e})") from None
        if w.ndim != 2 or w.shape[1] != 3 or w.shape[0] == 0:
            raise _aahp.ShapeError(f"weight_set must have shape (K, 3) with K >= 1, got {w.shape}")
        if w.shape[0] > _AA["max_weight_vectors"]:
            raise _aahp.TooLargeError(f"weight_set has {w.shape[0]} vectors, more than the limit of {_AA['max_weight_vectors']}")
        return w

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> _aahp.Planner:
        return _aahp.Planner.aahp(
            scenario._world_core(),
            scenario.goal,
            scenario._sensor(),
            self.weight_vectors(),
            self.use_astar,
            self.local_costs._tuple(),
            _triple(self.global_weights, "global_weights"),
            self.global_costs._tuple(),
            self.global_distance,
            reference,
            _lookahead(self.lookahead, scenario),
        )


@dataclass
class APF(Planner):
    """Classic artificial potential field with a fixed step ``R`` along the force.

    Parameters
    ----------
    use_astar : bool
        Attract to the A* look-ahead point ("APF with A*") instead of the goal.
    k_att : float
        Attractive gain (the attraction is ``k_att`` times the unit vector to the target).
    k_rep : float
        Repulsive gain of ``k_rep (1/d - 1/rho0) / d^2`` per unit angle of an all-round scan.
    influence : float
        Influence distance ``rho0`` (m) beyond the robot's body.
    n_rays : int
        Rays of the all-round scan the repulsion is computed from.
    path_margin : float, optional
        Inflation beyond the robot radius of the A* path that "APF with A*" follows (default:
        ``influence``).
    lookahead : float, optional
        Distance (m) of the attracting point on the A* path (default: the sensing range).
    """

    use_astar: bool = False
    k_att: float = _APF["k_att"]
    k_rep: float = _APF["k_rep"]
    influence: float = _APF["influence"]
    n_rays: int = _APF["n_rays"]
    path_margin: float | None = None
    lookahead: float | None = None
    name: str = "APF"

    def __post_init__(self) -> None:
        self.use_astar = _bool(self.use_astar, "use_astar")
        self.k_att = _real(self.k_att, "k_att", strict=True)
        self.k_rep = _real(self.k_rep, "k_rep")
        self.influence = _real(self.influence, "influence", strict=True)
        self.n_rays = _int(self.n_rays, "n_rays", _D["sensor"]["max_rays"])
        self.path_margin = None if self.path_margin is None else _real(self.path_margin, "path_margin")
        self.lookahead = _opt_real(self.lookahead, "lookahead")
        self.name = _name(self.name)

    @property
    def uses_astar(self) -> bool:  # type: ignore[override]
        return self.use_astar

    def reference_path(self, scenario: Scenario) -> np.ndarray | None:
        """APF with A* follows an A* path inflated by ``r + path_margin`` (default: the influence
        distance), so that the path itself lies outside the repulsive field; where that grid has no
        path it falls back to the scenario's own reference path."""
        if not self.use_astar:
            return None
        margin = self.influence if self.path_margin is None else self.path_margin
        try:
            return scenario.reference_path(margin=max(margin, scenario.astar_grid[1])).path
        except _aahp.UnreachableError:
            return scenario.reference_path().path

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> _aahp.Planner:
        return _aahp.Planner.apf(
            scenario._world_core(),
            scenario.goal,
            scenario._sensor(),
            self.use_astar,
            float(self.k_att),
            float(self.k_rep),
            float(self.influence),
            int(self.n_rays),
            reference,
            self.lookahead,
        )


def _opt_float(v: Any) -> float | None:
    return None if v is None else float(v)


def _opt_int(v: Any, name: str) -> int | None:
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise _aahp.InvalidValueError(f"{name} must be an integer >= 1, got {v!r}")
    return int(v)


@dataclass
class DWA(Planner):
    """The dynamic window approach (Fox, Burgard and Thrun 1997), the local planner of ROS
    move_base and Nav2 (DWB).

    The robot keeps a velocity state ``(v, w)``. Each step (one control period, the loop's
    ``step_length / robot_speed`` seconds) it samples the velocities reachable within the period
    under the acceleration limits, follows each as a circular arc to find the free length before
    an obstacle, rejects the arcs on which the robot could not drive the period and brake to a
    stop within it, and takes the best of ``alpha heading + beta dist + gamma velocity`` (each
    term normalised over the window).
    The proposed pose is the end of the chosen arc after one period. Every ``None`` takes the
    core's default, scaled to the scenario (``docs/planners.md``, section "DWA"): ``v_max`` is
    the robot speed, so a period at full speed covers the step length.

    With ``record=True`` a :class:`aahp.Decision` per step holds one candidate per velocity
    sample: the pose after one period, ``feasible`` = admissible, ``objectives`` = the raw
    (heading, dist, velocity) terms.

    Parameters
    ----------
    use_astar : bool
        Aim the heading term at the look-ahead point on the A* path (``"dwa"``, as ROS
        move_base/Nav2 follow the global plan) instead of the goal.
    lookahead : float, optional
        Distance (m) of that point; default: beyond the reach of every arc, ``v_max * horizon``
        plus the sensing range (a nearer target would rank arcs that pass it below arcs that stop
        short of it, and the robot would stall).
    v_max : float, optional
        Largest forward speed (m/s); default: the scenario's ``robot_speed``.
    w_max : float, optional
        Largest turn rate (rad/s); default: a quarter turn per control period.
    acc_v, acc_w : float, optional
        Acceleration limits (m/s^2, rad/s^2); default: ``v_max`` in two periods, ``w_max`` in one.
    horizon : float, optional
        Prediction horizon (s): the heading is measured at the end of each arc held this long, and
        obstacles are searched up to ``v_max * horizon`` along it; default: two periods (the
        period plus the braking distance from full speed).
    v_samples, w_samples : int, optional
        Samples of the window along ``v`` and ``w`` (default 11 and 21).
    chords_per_period : int, optional
        Chords of a simulated arc per ``v_max * period`` of its length (default 4).
    weights : tuple of 3 floats, optional
        ``(alpha, beta, gamma)``; default ``(0.8, 0.1, 0.1)``.
    path_distance, path_alignment, goal_distance, obstacle, oscillation : float, optional
        Weights (finite, >= 0) of the critics of Nav2's DWB, raw costs subtracted from the
        objective: the distance (m) from each arc's end to the reference path; the same from a
        point ``forward_point`` ahead of the end along its heading (alignment with the path); the
        distance (m) from the end to the local goal (the look-ahead point); the obstacle cost in
        ``[0, 1]`` along the arc (1 at the robot radius, 0 from ``inflation`` beyond it); 1 for
        turning the other way within ``oscillation_time`` of choosing a turn direction. The arc's
        end is the pose after the horizon, or where the free length ends. Default: under
        ``kinematics="unicycle"`` (velocity space) the tuned defaults of the core
        (``docs/planners.md``, "DWA in velocity space"); under ``"jump"`` all 0, so that the
        paper-model DWA (and its golden trajectories) is unchanged.
    forward_point : float, optional
        Distance (m) of the path-alignment point ahead of an arc's end (default 0.325, DWB's).
    inflation : float, optional
        Clearance (m) beyond the robot radius where the obstacle cost starts (default 0.3).
    oscillation_time : float, optional
        Time (s) after choosing a turn direction during which turning the other way costs
        (default 1).

    Examples
    --------
    >>> import aahp
    >>> res = aahp.simulate(aahp.scenario("four_obstacles"), "dwa")
    >>> res.outcome, res.collisions
    ('reached', 0)
    """

    use_astar: bool = True
    lookahead: float | None = None
    v_max: float | None = None
    w_max: float | None = None
    acc_v: float | None = None
    acc_w: float | None = None
    horizon: float | None = None
    v_samples: int | None = None
    w_samples: int | None = None
    chords_per_period: int | None = None
    weights: tuple[float, float, float] | None = None
    path_distance: float | None = None
    path_alignment: float | None = None
    goal_distance: float | None = None
    obstacle: float | None = None
    oscillation: float | None = None
    forward_point: float | None = None
    inflation: float | None = None
    oscillation_time: float | None = None
    name: str = "DWA"

    @property
    def uses_astar(self) -> bool:  # type: ignore[override]
        return self.use_astar

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> _aahp.Planner:
        sc = scenario
        v_max, w_max, acc_v, acc_w = (_opt_float(v) for v in (self.v_max, self.w_max, self.acc_v, self.acc_w))
        horizon, period = _opt_float(self.horizon), None
        if sc.kinematics == "unicycle":
            # In velocity space under the base's own limits: one window per scan, the limits of
            # the unicycle, and a horizon long enough to brake from full speed.
            period = 1.0 / sc.scan_rate
            v_max = sc.robot_speed if v_max is None else v_max
            w_max = sc.max_yaw_rate if w_max is None else w_max
            acc_v = sc.max_accel if acc_v is None else acc_v
            acc_w = sc.max_yaw_accel if acc_w is None else acc_w
            horizon = period + v_max / acc_v if horizon is None else horizon
        return _aahp.Planner.dwa(
            sc._world_core(),
            sc.goal,
            sc._sensor(),
            float(sc.robot_speed),
            bool(self.use_astar),
            reference,
            _opt_float(self.lookahead) if self.use_astar else None,
            v_max,
            w_max,
            acc_v,
            acc_w,
            horizon,
            _opt_int(self.v_samples, "DWA v_samples"),
            _opt_int(self.w_samples, "DWA w_samples"),
            _opt_int(self.chords_per_period, "DWA chords_per_period"),
            None if self.weights is None else _triple(self.weights, "DWA weights"),
            period,
            sc.kinematics == "unicycle",
            *(_opt_float(v) for v in (self.path_distance, self.path_alignment, self.goal_distance, self.obstacle,
                                      self.oscillation, self.forward_point, self.inflation, self.oscillation_time)),
        )


@dataclass
class PurePursuit(Planner):
    """Pure pursuit of the A* path: each step moves the step length along the circular arc
    (curvature ``2 sin(alpha) / L_d``) towards AAHP's look-ahead point on the A* path.

    No candidates and no obstacle handling beyond what the A* path gives: the ablation that
    shows what the AHP stages add. The arc is shortened so that it neither passes the look-ahead
    point nor turns more than ``max_turn``.

    Parameters
    ----------
    lookahead : float, optional
        Look-ahead distance ``L_d`` (m) on the A* path; default: AAHP's (twice the sensing range,
        the sensing range where the path bends out of sight), so that the target is AAHP's.
    max_turn : float, optional
        Largest heading change (rad) of one step; default: a quarter turn.

    Examples
    --------
    >>> import aahp
    >>> aahp.simulate(aahp.scenario("four_obstacles"), aahp.PurePursuit(lookahead=4.0)).outcome
    'reached'
    """

    lookahead: float | None = None
    max_turn: float | None = None
    name: str = "Pure pursuit"
    uses_astar: ClassVar[bool] = True

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> _aahp.Planner:
        if reference is None:
            raise _aahp.InvalidValueError("pure pursuit follows the A* path, but no reference path was given")
        return _aahp.Planner.pure_pursuit(
            scenario._world_core(),
            scenario.goal,
            scenario._sensor(),
            reference,
            _lookahead(self.lookahead, scenario),
            _opt_float(self.max_turn),
        )


class _OrcaCore:
    """The decision core of :class:`ORCA`: the loop's ``step`` interface over the core's
    ``OrcaRobot`` (one velocity per step, held for the step)."""

    def __init__(self, scenario: Scenario) -> None:
        self.robot = _aahp.OrcaRobot(scenario._world_core(), float(scenario.robot_radius), float(scenario.robot_speed))
        self.goal = (float(scenario.goal[0]), float(scenario.goal[1]))
        self.velocity = (0.0, 0.0)

    def step(self, x: float, y: float, th: float, scene: Any, discs: np.ndarray | None,
             horizon: tuple[float, float]) -> tuple[str, float, float, float, float, int]:
        dt = float(horizon[0])
        others = np.zeros((0, 5)) if discs is None else np.ascontiguousarray(np.asarray(discs, dtype=np.float64)[:, :5])
        vx, vy = self.robot.velocity((x, y), self.velocity, self.goal, others, dt)
        self.velocity = (vx, vy)
        nth = math.atan2(vy, vx) if math.hypot(vx, vy) > 1e-9 else th
        return "moved", x + vx * dt, y + vy * dt, nth, float("nan"), -1

    def step_scan(self, *args: Any) -> tuple[str, float, float, float, float, int]:
        raise _aahp.InvalidValueError("ORCA needs the movers' positions and velocities: use sensing='world'")

    def step_recovery(self, *args: Any) -> tuple[str, float, float, float, float, int]:
        raise _aahp.InvalidValueError("ORCA never reports stuck")  # pragma: no cover

    def set_reference(self, path: Any) -> None:  # pragma: no cover - ORCA follows no path
        pass


@dataclass
class ORCA(Planner):
    """ORCA (van den Berg, Guy, Lin and Manocha 2011) as the robot's policy, the baseline row of
    the CrowdNav benchmark (Chen et al. 2019): each step the robot takes the velocity ORCA gives
    it towards the goal among the movers it knows (world sensing: their positions and current
    velocities; the core's ``crowd::orca_velocity``, CrowdNav's parameters) and the map's walls,
    holds it for the step, and moves (holonomically) to where it leads. ORCA assumes every other
    agent takes half of each avoidance: humans who do not see the robot leave it too little room,
    as in the paper's ORCA row. It has no map planning (it may stop at a wall between it and
    the goal) and needs ``sensing="world"``.

    Examples
    --------
    >>> import aahp
    >>> w = aahp.World(size=(30.0, 10.0))  # ORCA slows for a wall it heads for within 5 s
    >>> sc = aahp.Scenario(w, (1, 5, 0), (9, 5), robot_radius=0.3, step_length=0.25, sensor_range=4.0)
    >>> res = aahp.simulate(sc, "orca")
    >>> res.outcome, round(res.time, 2)
    ('reached', 8.0)
    """

    name: str = "ORCA"

    def build(self, scenario: Scenario, reference: np.ndarray | None) -> Any:
        return _OrcaCore(scenario)


def paper_planners() -> dict[str, Planner]:
    """The planner behind each row of the paper's Tables 1-3 (``A* Path`` excluded), by row name.

    >>> list(paper_planners())[:2]
    ['AHP with W_obj1', 'AHP with W_obj2']
    """
    return {
        "AHP with W_obj1": AHP(weights=W_OBJ1, name="AHP with W_obj1"),
        "AHP with W_obj2": AHP(weights=W_OBJ2, name="AHP with W_obj2"),
        "AHP with W_obj3": AHP(weights=W_OBJ3, name="AHP with W_obj3"),
        "APF": APF(name="APF"),
        "APF with A*": APF(use_astar=True, name="APF with A*"),
        "AAHP without A*": AAHP(use_astar=False, name="AAHP without A*"),
        "AAHP": AAHP(name="AAHP"),
    }


def baseline_planners() -> dict[str, Planner]:
    """The baselines beyond the paper's rows, by name: DWA following the A* path, pure pursuit of
    the A* path, AHP with the paper's ``W_obj1`` on AAHP's A* target, and ORCA (the crowd
    benchmark's baseline).

    >>> list(baseline_planners())
    ['DWA', 'Pure pursuit', 'AHP with W_obj1 on A*', 'ORCA']
    """
    return {
        "DWA": DWA(name="DWA"),
        "Pure pursuit": PurePursuit(name="Pure pursuit"),
        "AHP with W_obj1 on A*": AHP(weights=W_OBJ1, use_astar=True, name="AHP with W_obj1 on A*"),
        "ORCA": ORCA(name="ORCA"),
    }


#: The string shortcuts of ``simulate``, as paper row (or baseline) names.
SHORTCUTS = {
    "aahp": "AAHP",
    "aahp-no-astar": "AAHP without A*",
    "ahp": "AHP with W_obj1",
    "apf": "APF",
    "apf-astar": "APF with A*",
    "dwa": "DWA",
    "pure-pursuit": "Pure pursuit",
    "ahp-astar": "AHP with W_obj1 on A*",
    "orca": "ORCA",
}


def planner_from_name(name: str) -> Planner:
    """The planner object for a string shortcut (``"aahp"``, ``"aahp-no-astar"``, ``"ahp"``,
    ``"apf"``, ``"apf-astar"``, ``"dwa"``, ``"pure-pursuit"``, ``"ahp-astar"``) or a paper table
    row or baseline name (``"AHP with W_obj3"``, ``"DWA"``, ...).

    >>> planner_from_name("apf-astar").use_astar
    True
    >>> planner_from_name("dwa").name
    'DWA'
    """
    rows = {**paper_planners(), **baseline_planners()}
    key = name.strip()
    try:
        return rows[SHORTCUTS.get(key, key)]
    except KeyError:
        known = ", ".join(repr(k) for k in (*SHORTCUTS, *rows))
        raise _aahp.UnknownMethodError(f"unknown planner {name!r}; known: {known}") from None


__all__ = [
    "AAHP",
    "AHP",
    "APF",
    "DWA",
    "ORCA",
    "SHORTCUTS",
    "Costs",
    "Planner",
    "PurePursuit",
    "W_OBJ1",
    "W_OBJ2",
    "W_OBJ3",
    "baseline_planners",
    "paper_planners",
    "planner_from_name",
]
