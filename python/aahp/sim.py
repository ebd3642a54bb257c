"""The one simulation loop, episode outcomes, the paper's metrics and ``compare``.

Each step the loop asks the Rust core for one decision (scan, candidates, local and global stage
or force) and records the trajectory; metrics are computed from the record. Planners are
strategies (:mod:`aahp.planners`), not copies of this loop.

>>> import aahp
>>> res = aahp.simulate(aahp.scenario("four_obstacles"), "aahp")
>>> res.outcome, res.success
('reached', True)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Iterable, Sequence

import numpy as np

from aahp import _aahp
from aahp.crowd import CrowdStepper, crowd_metrics
from aahp.planners import APF, Planner, planner_from_name
from aahp.replan import Replanner
from aahp.tracking import ScanTracker, exact_discs, wall_images
from aahp.scenario import DEFAULTS, MAX_SCANS_PER_STEP, Scenario

#: Every episode ends with exactly one of these.
OUTCOMES = ("reached", "stuck", "loop", "collision", "max_steps")

#: The paper's table rows, in the paper's order.
PAPER_METHODS = (
    "AHP with W_obj1",
    "AHP with W_obj2",
    "AHP with W_obj3",
    "APF",
    "A* Path",
    "APF with A*",
    "AAHP without A*",
    "AAHP",
)


@dataclass
class Decision:
    """What one AHP-family step saw and chose (recorded with ``simulate(..., record=True)``).

    ``candidates`` (g, 2) positions, ``feasible`` (g,) flags, ``objectives`` (g, 3) local
    (distance, rotation, safety), ``local_winners`` indices of the distinct local winners (AAHP),
    ``choice`` the chosen index (-1 when none), ``reference`` the point the distance objective
    was measured to, ``pose`` the robot's pose before the step, ``global_objectives`` (m, 3) the
    global stage's (distance to goal, rotation, scan safety) of each local winner (eqs. 16-18;
    empty when the stage did not run).
    """

    pose: tuple[float, float, float]
    candidates: np.ndarray
    feasible: np.ndarray
    objectives: np.ndarray
    local_winners: np.ndarray
    choice: int
    reference: tuple[float, float] | None
    global_objectives: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))


@dataclass
class Result:
    """One episode.

    Attributes
    ----------
    method : str
        The planner's name.
    outcome : str
        One of ``OUTCOMES``.
    success : bool
        ``outcome == "reached"``.
    path : ndarray (N+1, 2)
        Positions from the start to the last pose.
    headings : ndarray (N+1,)
        Headings (rad) at each position.
    distance : float
        Sum of step lengths (m).
    mean_heading_change : float
        Mean of ``|wrap(theta_k - theta_{k-1})|`` over the steps (rad); NaN for the A* row.
    mean_safety : float
        Mean over steps of ``R_avg / R_max`` of the robot's own forward scan; NaN for the A* row.
    steps : int
        Number of moves.
    time_per_step : float
        Wall-clock seconds per step, Python loop and planning included.
    planning_time : float
        Seconds spent building the planner (A* reference path included).
    decisions : list of Decision
        Per-step records (only with ``record=True``).
    reference_path : ndarray (M, 2) or None
        The path the planner followed (A*-based methods; the last one after a replan).
    reason : str
        Empty when the goal was reached; otherwise what happened and where, e.g.
        ``"no feasible candidate at (41.2, 17.9), heading 1.57"``.
    collisions : int
        Contacts found by the loop's independent check of every move (static, unknown or moving
        obstacles). With ``stop_on_collision`` the first one ends the episode.
    min_clearance : float
        Smallest distance (m) from the robot's disc to any obstacle over the episode, moving ones
        included (0 at a contact).
    time : float
        Simulated time (s) at the end of the episode.
    replans : int
        How often the A* reference path was re-planned (``replan="blocked"``).
    recoveries : int
        In-place turns of the ``rotate`` recovery.
    times : ndarray (N+1,)
        Simulated time (s) of each pose of ``path``.
    discomfort : float
        Fraction of the episode's time with a mover's disc within 0.2 m of the robot's disc
        (CrowdNav's discomfort distance; 0 without movers).
    min_separation : float
        Smallest gap (m) between the robot's disc and any mover's (its bounding disc) over the
        episode; negative at an overlap, ``inf`` without movers.
    mover_paths : list of ndarray (K, 3)
        Every mover's motion during the episode, rows (time, x, y) between which it moves
        linearly (a reactive mover's simulated track; a route mover's knots).
    """

    method: str
    outcome: str
    path: np.ndarray
    headings: np.ndarray
    distance: float
    mean_heading_change: float
    mean_safety: float
    steps: int
    time_per_step: float = 0.0
    planning_time: float = 0.0
    decisions: list[Decision] = field(default_factory=list)
    reference_path: np.ndarray | None = None
    reason: str = ""
    collisions: int = 0
    min_clearance: float = float("inf")
    time: float = 0.0
    replans: int = 0
    recoveries: int = 0
    times: np.ndarray = field(default_factory=lambda: np.zeros(1))
    discomfort: float = 0.0
    min_separation: float = float("inf")
    mover_paths: list[np.ndarray] = field(default_factory=list)

    @property
    def success(self) -> bool:
        """Whether the robot reached the goal."""
        return self.outcome == "reached"

    @property
    def timeout(self) -> bool:
        """Whether the episode ran out of steps or time (``outcome == "max_steps"``)."""
        return self.outcome == "max_steps"


def _wrap(a: float) -> float:
    a = math.fmod(a + math.pi, 2 * math.pi)
    if a <= 0:
        a += 2 * math.pi
    return a - math.pi


def _resolve(planner: str | Planner) -> Planner:
    if isinstance(planner, Planner):
        return planner
    if isinstance(planner, str):
        return planner_from_name(planner)
    raise _aahp.UnknownMethodError(f"planner must be a name or a planner object, got {type(planner).__name__}")


def _fmt(x: float, y: float) -> str:
    return f"({x:.2f}, {y:.2f})"


class _Checker:
    """The loop's independent check of every move: the robot's swept disc against the simulated
    world (the map, the unknown obstacles, the movers in space and time). It shares nothing with
    the planners but the world's exact geometry."""

    def __init__(self, scenario: Scenario, scene: Any, movers: Sequence[Any]) -> None:
        self.sc = scenario
        self.scene = scene
        self.movers = movers
        self.r = scenario.robot_radius
        self.min_clearance = math.inf

    def static(self, a: tuple[float, float], b: tuple[float, float]) -> float:
        if self.scene is not None:
            return float(self.scene.segment_clearance(a, b))
        return float(self.sc.world.segment_clearance(a, b))

    def move(self, a: tuple[float, float], b: tuple[float, float], t0: float, t1: float) -> str:
        """"" when the move from ``a`` (at ``t0``) to ``b`` (at ``t1``) is clear, otherwise what
        it touched."""
        what = ""
        c = self.static(a, b)
        self.min_clearance = min(self.min_clearance, max(c - self.r, 0.0))
        if c <= self.r:
            what = f"an obstacle (clearance {c:.3f} m <= r {self.r:.3f} m) moving from {_fmt(*a)} to {_fmt(*b)}"
        for m in self.movers:
            hit, d = m.contact(a, b, self.r, t0, t1)
            self.min_clearance = min(self.min_clearance, max(d - self.r, 0.0))
            if hit and not what:
                what = f"{m.name} at t = {t1:.1f} s near {_fmt(*b)}"
        return what


def _scene(scenario: Scenario) -> Any:
    """The simulated world when it differs from the map: the map's world plus the unknown
    obstacles and the movers beside it (a small dynamic set; the map's BVH is not rebuilt)."""
    if not scenario.dynamic:
        return None
    return _aahp.Scene(scenario._world_core(), [o._flat() for o in scenario.unknown])


def simulate(
    scenario: Scenario,
    planner: str | Planner = "aahp",
    *,
    record: bool = False,
    max_steps: int | None = None,
) -> Result:
    """Run one episode of ``planner`` in ``scenario``.

    Every move, whatever chose it, is checked by the loop against the simulated world (the
    robot's swept disc against the map, the unknown obstacles and the movers in space and time);
    a contact ends the episode as ``collision`` (or is counted, with
    ``stop_on_collision=False``). "reached" means the robot stands on the goal: once within
    ``goal_tolerance`` it drives straight onto the goal when that move is clear, and otherwise
    goes on planning.

    Parameters
    ----------
    scenario : Scenario
        The task.
    planner : str or Planner
        ``"aahp"``, ``"aahp-no-astar"``, ``"ahp"``, ``"apf"``, ``"apf-astar"``, a paper row name,
        or a planner object such as ``aahp.AHP(weights=(0.6, 0.2, 0.2))``.
    record : bool
        Keep a :class:`Decision` per step (for plots).
    max_steps : int, optional
        Override the scenario's step limit.

    Returns
    -------
    Result

    Raises
    ------
    UnreachableError
        For an A*-based planner when the goal is unreachable on the A* grid.
    AahpError
        For an internal failure of a planner (never turned into an outcome).
    """
    if not isinstance(scenario, Scenario):
        raise _aahp.ScenarioError(f"scenario: expected an aahp.Scenario, got {type(scenario).__name__}")
    p = _resolve(planner)
    if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or not 1 <= max_steps <= scenario_max_steps()):
        raise _aahp.ScenarioError(f"max_steps: must be an integer in [1, {scenario_max_steps()}], got {max_steps!r}")
    t0 = time.perf_counter()
    reference = p.reference_path(scenario)
    core = p.build(scenario, reference)
    planning_time = time.perf_counter() - t0

    sc = scenario
    limit = sc.step_limit if max_steps is None else int(max_steps)
    gx, gy = sc.goal
    tol = sc.tolerance
    cell = sc.loop_cell or sc.step
    dt = sc.step / sc.robot_speed
    scene = _scene(sc)
    crowd = CrowdStepper(sc)  # the reactive movers, stepped with the robot's moves
    movers = crowd.movers
    # The loop's scene holds the movers where they stand at the start of the step, and the
    # checker's static test sees them there too (for route movers, as it always has). Reactive
    # movers step into space the robot left, and out of space it enters: the checker gets a
    # scene without them and meets them in space and time only.
    check_scene = scene if not crowd.tracks else _scene(sc)
    check = _Checker(sc, check_scene, movers)
    goal_blocked = scene is not None and float(scene.clearance(gx, gy)) <= sc.robot_radius and not sc.movers
    lidar_fov, lidar_rays = sc.lidar
    scan_only = sc.sensing == "scan"
    replanner = Replanner(sc) if sc.replan == "blocked" and reference is not None else None
    current_ref = reference
    sensor = scene if scene is not None else sc.world
    predicting = sc.predict in ("auto", "linear")
    tracker = ScanTracker(sc, growth=sc.track_growth) if (scan_only and predicting) else None
    exact_movers = predicting and not scan_only and bool(sc.movers)
    horizon = dt + sc.dwell
    rotate = sc.recovery_mode == "rotate"
    traffic_waits = bool(sc.movers) and not sc.traffic_loops
    mover_radii = [(m, m.bounding_radius) for m in movers] if traffic_waits else []

    def imaged(discs: np.ndarray | None) -> np.ndarray | None:
        # Movers turn at walls: "auto" adds each disc's mirror image in the wall its course meets.
        if discs is None or not len(discs) or sc.predict != "auto":
            return discs
        return wall_images(sc.world, discs, horizon)
    x, y, th = sc.start
    xs, ys, ths, ts = [x], [y], [th], [0.0]
    safeties: list[float] = []
    visits: dict[tuple[int, int], int] = {}
    last_cell: tuple[int, int] | None = None
    decisions: list[Decision] = []
    outcome, reason = "max_steps", ""
    sim_t = 0.0
    collisions = turns = recoveries = 0
    is_apf = isinstance(p, APF)

    # The lidar's scans between two decisions (at ``scan_rate``) feed the tracker too.
    sub = min(MAX_SCANS_PER_STEP, max(1, int(math.floor(sc.scan_rate * dt + 1e-9)))) if tracker is not None else 1

    def movers_at(t: float) -> None:
        if scene is not None and sc.movers:
            scene.set_moving([m.shape_at(t)._flat() for m in movers])
            if check_scene is not scene:
                check_scene.set_moving([m.shape_at(t)._flat() for m in sc.movers if not m.reactive])

    def lidar(pose: tuple[float, float, float]) -> np.ndarray:
        return sensor.scan(pose, lidar_fov, lidar_rays, sc.sensor_range)

    def between(ax: float, ay: float, bx: float, by: float, bth: float, t0: float) -> None:
        if tracker is None:
            return
        for k in range(1, sub):
            f = k / sub
            movers_at(t0 + f * dt)
            pk = (ax + f * (bx - ax), ay + f * (by - ay), bth)
            tracker.observe(pk, lidar(pk), lidar_fov, t0 + f * dt)

    def record_pose() -> None:
        xs.append(x)
        ys.append(y)
        ths.append(th)
        ts.append(sim_t)

    t1 = time.perf_counter()
    steps = 0
    while True:
        dg = math.hypot(gx - x, gy - y)
        if dg <= tol:
            if dg == 0.0:
                outcome = "reached"
                break
            # Within tolerance: drive straight onto the goal when that move is clear.
            t_end = sim_t + dg / sc.robot_speed
            crowd.advance((x, y), (gx, gy), sim_t, t_end, sc.robot_radius)
            hit = check.move((x, y), (gx, gy), sim_t, t_end)
            if not hit:
                th = math.atan2(gy - y, gx - x)
                x, y, sim_t = gx, gy, t_end
                record_pose()
                steps += 1
                outcome = "reached"
                break
        if goal_blocked and dg <= sc.sensor_range:
            outcome = "stuck"
            reason = f"the goal {_fmt(gx, gy)} is occupied by an obstacle not on the map (seen from {_fmt(x, y)})"
            break
        if steps >= limit:
            outcome = "max_steps"
            reason = f"step limit {limit} reached at {_fmt(x, y)}, {dg:.2f} m from the goal"
            break
        if sc.time_limit is not None and sim_t >= sc.time_limit - 1e-9:
            outcome = "max_steps"
            reason = f"time limit {sc.time_limit:g} s reached at {_fmt(x, y)}, {dg:.2f} m from the goal"
            break
        movers_at(sim_t)
        ranges = lidar((x, y, th)) if (scan_only or replanner) else None
        if replanner is not None and current_ref is not None and ranges is not None:
            seen = replanner.observe((x, y, th), ranges, lidar_fov, sim_t)
            if replanner.blocked(current_ref, (x, y), seen):
                new = replanner.replan((x, y), steps, sim_t)
                if new is not None:
                    core.set_reference(new)
                    current_ref = new
        if scan_only and ranges is not None:
            inc = lidar_fov / (lidar_rays - 1) if lidar_rays > 1 else 0.0
            discs = imaged(tracker.update((x, y, th), ranges, lidar_fov, sim_t)) if tracker is not None else None
            status, nx, ny, nth, safety, choice = core.step_scan(
                x, y, th, ranges, -0.5 * lidar_fov, inc, sc.sensor_range, sc.margin, discs, (dt, sc.dwell)
            )
        else:
            discs = imaged(exact_discs(sc, sim_t, dt, movers)) if exact_movers else None
            status, nx, ny, nth, safety, choice = core.step(x, y, th, scene, discs, (dt, sc.dwell))
        if record and not is_apf:
            decisions.append(_decision(core, (x, y, th), choice))
        if status == "stuck" and rotate and not is_apf:
            # The way out: the best feasible candidate all round the robot (it turns to that
            # heading and moves there); failing that, a turn in place below.
            modes = ("all-round", "evade") if discs is not None and len(discs) else ("all-round",)
            for mode in modes:
                if scan_only:
                    status, nx, ny, nth, safety, choice = core.step_recovery(
                        mode, x, y, th, None, discs, (dt, sc.dwell), ranges, -0.5 * lidar_fov, inc, sc.sensor_range, sc.margin
                    )
                else:
                    status, nx, ny, nth, safety, choice = core.step_recovery(mode, x, y, th, scene, discs, (dt, sc.dwell))
                if status != "stuck":
                    break
            if status != "stuck":
                recoveries += 1
                if record:
                    decisions.pop()  # the forward decision that found nothing; the all-round one is not recorded
        if status == "stuck":
            if rotate and turns < sc.recovery_turns:
                # Turn in place (a turn takes one step's time; movers keep moving).
                turns += 1
                recoveries += 1
                crowd.advance((x, y), (x, y), sim_t, sim_t + dt, sc.robot_radius)
                hit = check.move((x, y), (x, y), sim_t, sim_t + dt)
                between(x, y, x, y, _wrap(th + sc.recovery_turn), sim_t)
                sim_t += dt
                th = _wrap(th + sc.recovery_turn)
                record_pose()
                if hit:
                    collisions += 1
                    if sc.stop_on_collision:
                        outcome, reason = "collision", f"contact with {hit} while turning in place"
                        break
                continue
            outcome = "stuck"
            after = f" after {turns} in-place turns" if turns else ""
            reason = f"no feasible candidate at {_fmt(x, y)}, heading {th:.2f}{after}"
            break
        turns = 0
        crowd.advance((x, y), (nx, ny), sim_t, sim_t + dt, sc.robot_radius)
        hit = check.move((x, y), (nx, ny), sim_t, sim_t + dt)
        between(x, y, nx, ny, nth, sim_t)
        safeties.append(safety)
        x, y, th = nx, ny, nth
        sim_t += dt
        record_pose()
        steps += 1
        if hit:
            collisions += 1
            if sc.stop_on_collision:
                outcome, reason = "collision", f"contact with {hit}"
                break
        key = (int(math.floor(x / cell)), int(math.floor(y / cell)))
        if key == last_cell:
            continue  # still in the same cell: not a new entry (a slow robot is not looping)
        last_cell = key
        if traffic_waits and any(math.dist(m.center_at(sim_t), (x, y)) - m_r <= sc.sensor_range for m, m_r in mover_radii):
            continue  # dodging walkers in view is waiting for traffic, not the paper's loop
        visits[key] = visits.get(key, 0) + 1
        if visits[key] > sc.loop_visits:
            outcome = "loop"
            reason = f"entered the {cell:g} m cell at {_fmt(x, y)} more than {sc.loop_visits} times"
            if dg <= tol:
                reason += "; the goal is within tolerance but the straight move onto it is blocked"
            break
    elapsed = time.perf_counter() - t1

    path = np.column_stack([xs, ys])
    headings = np.asarray(ths)
    times = np.asarray(ts)
    mover_paths = crowd.paths(sim_t) if movers else []
    discomfort, separation = crowd_metrics(path, times, mover_paths, [m.bounding_radius for m in movers], sc.robot_radius)
    seg = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1]))
    dth = [abs(_wrap(b - a)) for a, b in zip(ths[:-1], ths[1:])]
    return Result(
        method=getattr(p, "name", type(p).__name__),
        outcome=outcome,
        path=path,
        headings=headings,
        distance=float(seg.sum()),
        mean_heading_change=float(np.mean(dth)) if dth else 0.0,
        mean_safety=float(np.mean(safeties)) if safeties else float("nan"),
        steps=steps,
        time_per_step=elapsed / max(steps, 1),
        planning_time=planning_time,
        decisions=decisions,
        reference_path=current_ref,
        reason=reason,
        collisions=collisions,
        min_clearance=check.min_clearance,
        time=sim_t,
        replans=replanner.replans if replanner is not None else 0,
        recoveries=recoveries,
        times=times,
        discomfort=discomfort,
        min_separation=separation,
        mover_paths=mover_paths,
    )


def scenario_max_steps() -> int:
    """The largest step limit an episode may be given (the core's bound)."""
    return int(DEFAULTS["episode"]["max_steps"])


def _decision(core: _aahp.Planner, pose: tuple[float, float, float], choice: int) -> Decision:
    pts, feas, objs, winners, ref, glob = core.last_decision()
    return Decision(
        pose=pose,
        candidates=pts,
        feasible=feas,
        objectives=objs,
        local_winners=winners,
        choice=int(choice),
        reference=ref,
        global_objectives=glob,
    )


def astar_result(scenario: Scenario) -> Result:
    """The paper's "A* Path" row: the A* grid path itself (length only)."""
    ref = scenario.reference_path()
    path = np.asarray(ref.grid_path)
    d = np.diff(path, axis=0)
    headings = np.concatenate([[scenario.start[2]], np.arctan2(d[:, 1], d[:, 0])])
    return Result(
        method="A* Path",
        outcome="reached",
        path=path,
        headings=headings,
        distance=float(ref.grid_length),
        mean_heading_change=float("nan"),
        mean_safety=float("nan"),
        steps=len(path) - 1,
        reference_path=path,
    )


def compare(
    scenario: Scenario,
    methods: Sequence[str | Planner] | None = None,
    *,
    record: bool = False,
) -> dict[str, Result]:
    """The paper's table for one scenario: ``{method name: Result}`` in the paper's row order.

    Parameters
    ----------
    scenario : Scenario
    methods : sequence of str or Planner, optional
        Rows to run (paper row names such as ``"AAHP"`` or ``"A* Path"``, shortcuts such as
        ``"apf"``, or planner objects); default: all eight rows of the paper.
    record : bool
        Record decisions (for plots).

    >>> import aahp
    >>> table = aahp.compare(aahp.scenario("four_obstacles"), methods=["A* Path", "AAHP"])
    >>> list(table)
    ['A* Path', 'AAHP']
    """
    wanted: Iterable[str | Planner] = PAPER_METHODS if methods is None else methods
    out: dict[str, Result] = {}
    for m in wanted:
        if m == "A* Path":
            out["A* Path"] = astar_result(scenario)
            continue
        res = simulate(scenario, m, record=record)
        key, k = res.method, 2
        while key in out:  # two planner objects with the same name
            key, k = f"{res.method} ({k})", k + 1
        out[key] = res
    return out


__all__ = ["OUTCOMES", "PAPER_METHODS", "Decision", "Result", "astar_result", "compare", "simulate"]
