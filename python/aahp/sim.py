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
from aahp.worlds.crowd import CrowdStepper, crowd_metrics
from aahp.nav.planners import Planner, planner_from_name
from aahp.nav.navigator import Command, Navigator, _resolve
from aahp.nav.tracking import exact_discs
from aahp.worlds.scenario import DEFAULTS, MAX_SCANS_PER_STEP, Scenario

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
        Simulated time (s) of each pose of ``path`` / ``headings``.
    velocities : ndarray (N+1, 2)
        ``(v, w)`` (m/s, rad/s) commanded at each pose, for the motion to the next one (the last
        pose: the robot's final command, zero once stopped). With ``kinematics="unicycle"`` every
        one is within the scenario's limits; with ``"jump"`` it is the mean velocity of the jump
        (the paper's turns are instant, so ``w`` is not bounded).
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
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    velocities: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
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
    if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or not 1 <= max_steps <= scenario_max_steps()):
        raise _aahp.ScenarioError(f"max_steps: must be an integer in [1, {scenario_max_steps()}], got {max_steps!r}")
    t0 = time.perf_counter()
    nav = Navigator(scenario, _resolve(planner))
    planning_time = time.perf_counter() - t0
    limit = scenario.step_limit if max_steps is None else int(max_steps)
    return _Host(scenario, nav, record).run(limit, planning_time)


class _Truth:
    """The simulated world of one episode, shared by the hosts (``simulate``, ``aahp ros sim``):
    the scene the lidar scans (the map, the unknown obstacles, the movers where they stand), the
    reactive movers stepped with the robot's moves, and the independent check of every move."""

    def __init__(self, sc: Scenario) -> None:
        self.sc = sc
        self.scene = _scene(sc)
        self.crowd = CrowdStepper(sc)  # the reactive movers, stepped with the robot's moves
        self.movers = self.crowd.movers
        # The scene holds the movers where they stand at the start of the step, and the
        # checker's static test sees them there too (for route movers, as it always has). Reactive
        # movers step into space the robot left, and out of space it enters: the checker gets a
        # scene without them and meets them in space and time only.
        self.check_scene = self.scene if not self.crowd.tracks else _scene(sc)
        self.check = _Checker(sc, self.check_scene, self.movers)
        self.sensor = self.scene if self.scene is not None else sc.world

    def movers_at(self, t: float) -> None:
        """Put the movers where they are at ``t`` (s)."""
        if self.scene is not None and self.sc.movers:
            self.scene.set_moving([m.shape_at(t)._flat() for m in self.movers])
            if self.check_scene is not self.scene:
                self.check_scene.set_moving([m.shape_at(t)._flat() for m in self.sc.movers if not m.reactive])

    def move(self, a: tuple[float, float], b: tuple[float, float], t0: float, t1: float) -> str:
        """Step the crowd with the robot's move from ``a`` (at ``t0``) to ``b`` (at ``t1``), then
        check it: "" when clear, otherwise what it touched."""
        self.crowd.advance(a, b, t0, t1, self.sc.robot_radius)
        return self.check.move(a, b, t0, t1)


class _Host:
    """The simulator around one :class:`~aahp.Navigator`: each tick it advances the movers,
    scans, ticks the navigator, integrates the kinematics and checks the move; it judges the
    episode (goal, step limit, loops, contacts) and records it."""

    def __init__(self, sc: Scenario, nav: Navigator, record: bool) -> None:
        self.sc, self.nav, self.record = sc, nav, record
        self.truth = _Truth(sc)
        self.scene, self.crowd, self.movers = self.truth.scene, self.truth.crowd, self.truth.movers
        self.check, self.sensor = self.truth.check, self.truth.sensor
        self.fov, self.rays = sc.lidar
        self.inc = self.fov / (self.rays - 1) if self.rays > 1 else 0.0
        self.scan_only = sc.sensing == "scan"
        self.exact_movers = sc.predict in ("auto", "linear", "orca") and not self.scan_only and bool(sc.movers)
        # ORCA as the robot's policy avoids the humans as they move now, one agent each (with
        # ``predict="orca"`` the planners get ORCA's prediction run forward, and the discs at the
        # current velocity beside it: two discs a human).
        self.rollout = not nav.is_policy
        self.unicycle = sc.kinematics == "unicycle"
        self.dt = nav.step_time if not self.unicycle else nav.period
        # Jump: the lidar's scans between two decisions (at scan_rate) feed the tracker too.
        self.sub = min(MAX_SCANS_PER_STEP, max(1, int(math.floor(sc.scan_rate * nav.step_time + 1e-9)))) if nav.tracks else 1
        # Unicycle: a scan every this many control periods.
        self.scan_every = max(1, int(round(sc.control_rate / sc.scan_rate)))

    def movers_at(self, t: float) -> None:
        self.truth.movers_at(t)

    def lidar(self, pose: tuple[float, float, float]) -> np.ndarray:
        return self.sensor.scan(pose, self.fov, self.rays, self.sc.sensor_range)

    def between(self, a: tuple[float, float], b: tuple[float, float, float], t0: float) -> None:
        """Jump kinematics: the scans the tracker takes during a move from ``a`` to ``b``."""
        if not self.nav.tracks or not self.scan_only:
            return
        for k in range(1, self.sub):
            f = k / self.sub
            self.movers_at(t0 + f * self.dt)
            pk = (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), b[2])
            self.nav.observe(t0 + f * self.dt, pk, self.lidar(pk), self.fov)

    def tick(self, t: float, pose: tuple[float, float, float], vel: tuple[float, float], tick: int) -> Command:
        """Scan (or the exact world) and one navigator tick."""
        nav, sc = self.nav, self.sc
        self.movers_at(t)
        if self.scan_only:
            if self.unicycle and tick % self.scan_every:
                return nav._tick(t, pose, vel)
            # Perception, memory and the decision in one core call.
            return nav._tick(
                t, pose, vel, ranges=self.lidar(pose), angle_min=-0.5 * self.fov, angle_increment=self.inc,
                range_max=sc.sensor_range, perceive=self.fov,
            )
        if nav.remembers and (not self.unicycle or tick % self.scan_every == 0):
            nav.perceive(t, pose, self.lidar(pose), self.fov)
        discs = nav.imaged(exact_discs(sc, t, nav.step_time, self.movers, self.rollout)) if self.exact_movers else None
        if self.scene is not None:
            return nav._tick(t, pose, vel, scene=self.scene, movers=discs)
        return nav._tick(t, pose, vel, exact=True, movers=discs)

    def run(self, limit: int, planning_time: float) -> Result:
        sc, nav, check = self.sc, self.nav, self.check
        gx, gy = sc.goal
        cell = sc.loop_cell or sc.step
        goal_blocked = self.scene is not None and float(self.scene.clearance(gx, gy)) <= sc.robot_radius and not sc.movers
        traffic_waits = bool(sc.movers) and not sc.traffic_loops
        mover_radii = [(m, m.bounding_radius) for m in self.movers] if traffic_waits else []
        # Jump: ``limit`` moves; unicycle: the time they would take, in control periods.
        max_ticks = limit if not self.unicycle else int(math.ceil(limit * nav.step_time / nav.period))
        x, y, th = sc.start
        v = w = 0.0
        xs, ys, ths, ts, cmds = [x], [y], [th], [0.0], []
        safeties: list[float] = []
        decisions: list[Decision] = []
        visits: dict[tuple[int, int], int] = {}
        last_cell: tuple[int, int] | None = None
        outcome, reason = "max_steps", ""
        sim_t = 0.0
        collisions = steps = ticks = 0
        record_decisions = self.record and not nav.is_apf and nav.records
        t1 = time.perf_counter()
        while True:
            dg = math.hypot(gx - x, gy - y)
            if goal_blocked and dg <= sc.sensor_range:
                outcome = "stuck"
                reason = f"the goal {_fmt(gx, gy)} is occupied by an obstacle not on the map (seen from {_fmt(x, y)})"
                break
            if sc.time_limit is not None and sim_t >= sc.time_limit - 1e-9 and dg > 0:
                reason = f"time limit {sc.time_limit:g} s reached at {_fmt(x, y)}, {dg:.2f} m from the goal"
                break
            if (steps if not self.unicycle else ticks) >= max_ticks and dg > 0:
                if self.unicycle:
                    reason = f"time limit {max_ticks * nav.period:.1f} s ({limit} steps of {nav.step_time:.2f} s) reached at {_fmt(x, y)}, {dg:.2f} m from the goal"
                else:
                    reason = f"step limit {limit} reached at {_fmt(x, y)}, {dg:.2f} m from the goal"
                break
            cmd = self.tick(sim_t, (x, y, th), (v, w), ticks)
            if cmd.status == "reached":
                outcome = "reached"
                break
            if cmd.status == "stuck":
                outcome, reason = "stuck", cmd.reason
                break
            if cmd.decided and record_decisions and cmd.status == "driving":
                decisions.append(_decision(nav, (x, y, th), cmd.choice))
            if self.unicycle:
                v, w = cmd.v, cmd.w
                nx, ny, nth = _aahp.unicycle_integrate((x, y, th), (v, w), nav.period)
                duration = nav.period
                turn = False
            else:
                assert cmd.pose is not None
                nx, ny, nth = cmd.pose
                v, w = cmd.v, cmd.w
                # The recovery's turn in place (a planner's own standing turn, DWA's, is a step).
                turn = cmd.status == "recovering" and nx == x and ny == y
                # A decided move or a turn takes one step's time; the straight move onto the goal
                # takes its length over the speed.
                duration = self.dt if (cmd.decided or turn) else math.hypot(nx - x, ny - y) / sc.robot_speed
            cmds.append((v, w))
            hit = self.truth.move((x, y), (nx, ny), sim_t, sim_t + duration)
            if not self.unicycle:
                self.between((x, y), (nx, ny, nth), sim_t)
            if cmd.decided and not turn and math.isfinite(cmd.scan_safety):
                safeties.append(cmd.scan_safety)
            x, y, th = nx, ny, nth
            sim_t += duration
            ticks += 1
            xs.append(x)
            ys.append(y)
            ths.append(th)
            ts.append(sim_t)
            if hit:
                collisions += 1
                if sc.stop_on_collision:
                    outcome = "collision"
                    reason = f"contact with {hit} while turning in place" if turn else f"contact with {hit}"
                    break
            if turn:
                continue  # a turn in place is not a move: no step, no loop cell entry
            steps += 1
            if not self.unicycle and x == gx and y == gy:
                outcome = "reached"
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
                if dg <= sc.tolerance:
                    reason += "; the goal is within tolerance but the straight move onto it is blocked"
                break
        elapsed = time.perf_counter() - t1
        cmds.append((0.0, 0.0) if outcome == "reached" else (v, w))
        path = np.column_stack([xs, ys])
        times = np.asarray(ts)
        mover_paths = self.crowd.paths(sim_t) if self.movers else []
        discomfort, separation = crowd_metrics(
            path, times, mover_paths, [m.bounding_radius for m in self.movers], sc.robot_radius
        )
        seg = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1]))
        dth = [abs(_wrap(b - a)) for a, b in zip(ths[:-1], ths[1:])]
        return Result(
            method=getattr(nav.planner, "name", type(nav.planner).__name__),
            outcome=outcome,
            path=path,
            headings=np.asarray(ths),
            distance=float(seg.sum()),
            mean_heading_change=float(np.mean(dth)) if dth else 0.0,
            mean_safety=float(np.mean(safeties)) if safeties else float("nan"),
            steps=steps if not self.unicycle else ticks,
            time_per_step=elapsed / max(steps if not self.unicycle else ticks, 1),
            planning_time=planning_time,
            decisions=decisions,
            reference_path=nav.current_reference,
            reason=reason,
            collisions=collisions,
            min_clearance=check.min_clearance,
            time=sim_t,
            replans=nav.replans,
            recoveries=nav.recoveries,
            times=times,
            velocities=np.asarray(cmds, dtype=float).reshape(-1, 2),
            discomfort=discomfort,
            min_separation=separation,
            mover_paths=mover_paths,
        )


def scenario_max_steps() -> int:
    """The largest step limit an episode may be given (the core's bound)."""
    return int(DEFAULTS["episode"]["max_steps"])


def _decision(nav: Navigator, pose: tuple[float, float, float], choice: int) -> Decision:
    pts, feas, objs, winners, ref, glob = nav.last_decision()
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
