"""Crowd-navigation scenarios: the CrowdNav benchmark's circle and square crossing (Chen et al.
2019, "Crowd-Robot Interaction", ``crowd_sim/envs/crowd_sim.py`` of github.com/vita-epfl/CrowdNav,
MIT licence) and ORCA crowds on the real building maps.

``random_scenarios("circle_crossing", n, seed)``: ``n_humans`` (5; the study also runs 10 and 20)
humans, discs of 0.3 m at a preferred 1 m/s, start on a 4 m circle about the origin with a
uniform noise of +-0.5 m on each coordinate and walk to the point opposite their start; a start
(or goal) closer than the two radii plus the 0.2 m discomfort distance to another agent's start
(goal) is drawn again, as CrowdNav does. ``"square_crossing"``: starts on one half of a 10 m
square, goals on the other half. The robot, a 0.3 m disc at 1 m/s, goes from (0, -4) to (0, 4).

The robot's scenario fields follow the benchmark (``docs/crowds.md`` lists them): radius 0.3 m,
``robot_speed`` 1 m/s, ``step_length`` 0.25 m (a decision every 0.25 s, CrowdNav's time step),
``time_limit`` 25 s (a timeout is the ``max_steps`` outcome), ``goal_tolerance`` 0.3 m (CrowdNav
counts the goal reached within the robot's radius; here the robot then drives onto it), a 6 m,
360-ray lidar (``sensor_range``; the benchmark's robot knows every human exactly, which is
``sensing="world"``, the default), 145 candidates all round (``fov`` 2 pi), predicted human
discs growing at 0.3 m/s with world sensing, 0.25 m/s with scan sensing (``track_growth``), with
world sensing each human predicted by ORCA run forward on the observed crowd as well
(``predict="orca"``), a move safe when the robot could stand at the candidate or go on at its
velocity for the dwell (``dwell_go_on``), the target turned out of the predicted humans' way
over 3 s (``lead_time``; all chosen on development seeds 0-999, ``docs/crowds.md``,
"Predicting people", "Going on" and "Aiming past the crowd"), the humans blind
to the robot (``sees_robot=False``, the benchmark's "invisible" setting) unless asked. The map is a 30 m x 30 m open square about the origin (the
benchmark has no walls; its border is beyond ORCA's 5 s obstacle horizon at 1 m/s from every
start and goal).

``random_scenarios("crowd_rooms", n, seed)``: problem ``seed`` of ``"rosmaps"`` (its map, start,
goal and robot) with ``n_humans`` ORCA humans (0.25-0.3 m discs, 0.5-1.0 m/s) walking between
free points near the robot's route along the map's A* routes (via points).

>>> sc = circle_crossing(0)
>>> len(sc.movers), sc.movers[0].policy, sc.time_limit, sc.step
(5, 'orca', 25.0, 0.25)
"""

from __future__ import annotations

import dataclasses
import math
import random
from typing import Any

import numpy as np

from aahp import _aahp
from aahp.worlds.dynamic import Mover
from aahp.studies.random_maps import _free_point, _rosmap_problem, register_kind, scenario_name
from aahp.worlds.scenario import Scenario
from aahp.worlds.world import Circle, World

#: CrowdNav's ``[sim]`` and ``[humans]``/``[robot]`` values (``crowd_nav/configs/env.config``).
CIRCLE_RADIUS = 4.0
SQUARE_WIDTH = 10.0
HUMAN_RADIUS = 0.3
HUMAN_SPEED = 1.0
ROBOT_RADIUS = 0.3
ROBOT_SPEED = 1.0
TIME_STEP = 0.25
TIME_LIMIT = 25.0
DISCOMFORT_DIST = 0.2
#: The target's velocity-obstacle look-ahead (s), chosen on development seeds 0-999.
LEAD_TIME = 3.0
#: Half the side of the open map (m): ORCA slows an agent that heads for a wall within its 5 s
#: obstacle horizon, so the border stays beyond that (the benchmark has no walls).
HALF_MAP = 15.0
#: Numbers of humans the benchmark's crowd sizes use.
CROWD_SIZES = (5, 10, 20)


def _rng(kind: str, seed: int) -> random.Random:
    return random.Random(f"aahp/{kind}/{seed}")


def _check(kind: str, n_humans: Any, policy: Any, sees_robot: Any, sensing: Any) -> None:
    if isinstance(n_humans, bool) or not isinstance(n_humans, int) or not 0 <= n_humans <= 40:
        raise _aahp.InvalidValueError(f"{kind}: n_humans must be an integer in [0, 40], got {n_humans!r}")
    if policy not in ("orca", "social-force"):
        raise _aahp.InvalidValueError(f"{kind}: policy must be 'orca' or 'social-force', got {policy!r}")
    if not isinstance(sees_robot, bool):
        raise _aahp.InvalidValueError(f"{kind}: sees_robot must be a bool, got {sees_robot!r}")
    if sensing not in ("world", "scan"):
        raise _aahp.InvalidValueError(f"{kind}: sensing must be 'world' or 'scan', got {sensing!r}")


def _benchmark_scenario(kind: str, seed: int, humans: list[tuple[float, float, float, float]], policy: str,
                        sees_robot: bool, sensing: str, **fields: Any) -> Scenario:
    movers = tuple(
        Mover(Circle(px, py, HUMAN_RADIUS), goal=(gx, gy), policy=policy, speed=HUMAN_SPEED,
              sees_robot=sees_robot, name=f"human {i}")
        for i, (px, py, gx, gy) in enumerate(humans)
    )
    world = World(size=(2 * HALF_MAP, 2 * HALF_MAP), origin=(-HALF_MAP, -HALF_MAP))
    seen = "visible" if sees_robot else "invisible"
    kw: dict[str, Any] = dict(
        # The robot's settings for crowds, chosen on development seeds (docs/crowds.md):
        # candidates all round (it may step aside or back), predicted human discs growing at
        # 0.3 m/s with world sensing and 0.25 m/s with scan sensing (a human's velocity changes as
        # it gives way to others; a scan track's velocity is an estimate), with world sensing the
        # humans predicted by ORCA run forward on the observed crowd as well (predict="orca"),
        # and a move safe when the robot can stand or go on at its velocity for the dwell
        # (dwell_go_on: a robot as fast as the humans need not be able to stop in their way),
        # and the target turned onto the nearest heading clear of the predicted humans for 3 s
        # (lead_time: it aims past the crowd instead of at it).
        fov=2 * math.pi,
        n_candidates=145,
        track_growth=0.3 if sensing == "world" else 0.25,
        predict="orca",
        dwell_go_on=True,
        lead_time=LEAD_TIME,
        robot_speed=ROBOT_SPEED,
        time_limit=TIME_LIMIT,
        goal_tolerance=ROBOT_RADIUS,
        max_steps=int(4 * TIME_LIMIT / TIME_STEP),
        movers=movers,
        sensing=sensing,
        name=scenario_name(kind, seed),
        description=f"CrowdNav {kind.replace('_', ' ')}: {len(movers)} {policy} humans, robot {seen}, seed {seed}",
    )
    kw.update(fields)
    return Scenario.for_robot(world, (0.0, -CIRCLE_RADIUS, math.pi / 2), (0.0, CIRCLE_RADIUS), radius=ROBOT_RADIUS,
                              lidar_range=6.0, step_length=TIME_STEP * ROBOT_SPEED, **kw)


def _far(p: tuple[float, float], others: list[tuple[float, float]], r_other: list[float]) -> bool:
    return all(math.dist(p, q) >= HUMAN_RADIUS + r + DISCOMFORT_DIST for q, r in zip(others, r_other))


def circle_crossing(seed: int = 0, n_humans: int = 5, policy: str = "orca", sees_robot: bool = False,
                    sensing: str = "world", **fields: Any) -> Scenario:
    """CrowdNav's circle crossing, episode ``seed`` (see the module docs).

    Parameters
    ----------
    seed : int
    n_humans : int
        5 (the benchmark), 10 or 20 (up to 40).
    policy : {"orca", "social-force"}
        The humans' policy (CrowdNav's: ORCA).
    sees_robot : bool
        The humans avoid the robot (the benchmark's "visible" setting); False: "invisible".
    sensing : {"world", "scan"}
    **fields
        Scenario fields to override.

    >>> sc = circle_crossing(3, n_humans=10, sees_robot=True)
    >>> len(sc.movers), sc.movers[0].sees_robot
    (10, True)
    """
    _check("circle_crossing", n_humans, policy, sees_robot, sensing)
    rng = _rng("circle_crossing", seed)
    starts: list[tuple[float, float]] = [(0.0, -CIRCLE_RADIUS)]
    goals: list[tuple[float, float]] = [(0.0, CIRCLE_RADIUS)]
    radii = [ROBOT_RADIUS]
    humans = []
    for _ in range(n_humans):
        for _attempt in range(10_000):
            a = rng.random() * 2 * math.pi
            px = CIRCLE_RADIUS * math.cos(a) + (rng.random() - 0.5) * HUMAN_SPEED
            py = CIRCLE_RADIUS * math.sin(a) + (rng.random() - 0.5) * HUMAN_SPEED
            if _far((px, py), starts, radii) and _far((-px, -py), goals, radii):
                break
        else:
            raise _aahp.ScenarioError(f"circle_crossing: no room for {n_humans} humans (seed {seed})")
        starts.append((px, py))
        goals.append((-px, -py))
        radii.append(HUMAN_RADIUS)
        humans.append((px, py, -px, -py))
    return _benchmark_scenario("circle_crossing", seed, humans, policy, sees_robot, sensing, **fields)


def square_crossing(seed: int = 0, n_humans: int = 5, policy: str = "orca", sees_robot: bool = False,
                    sensing: str = "world", **fields: Any) -> Scenario:
    """CrowdNav's square crossing, episode ``seed``: each human starts on a random half of a
    10 m square (``x`` of one sign) and walks to a random point of the other half; parameters as
    :func:`circle_crossing`.

    >>> sc = square_crossing(1)
    >>> all((m.shape.cx > 0) != (m.goal[0] > 0) for m in sc.movers)
    True
    """
    _check("square_crossing", n_humans, policy, sees_robot, sensing)
    rng = _rng("square_crossing", seed)
    starts: list[tuple[float, float]] = [(0.0, -CIRCLE_RADIUS)]
    goals: list[tuple[float, float]] = [(0.0, CIRCLE_RADIUS)]
    radii = [ROBOT_RADIUS]
    humans = []
    for _ in range(n_humans):
        sign = -1.0 if rng.random() > 0.5 else 1.0
        for _attempt in range(10_000):
            px = rng.random() * SQUARE_WIDTH * 0.5 * sign
            py = (rng.random() - 0.5) * SQUARE_WIDTH
            if _far((px, py), starts, radii):
                break
        else:
            raise _aahp.ScenarioError(f"square_crossing: no room for {n_humans} humans (seed {seed})")
        for _attempt in range(10_000):
            gx = rng.random() * SQUARE_WIDTH * 0.5 * -sign
            gy = (rng.random() - 0.5) * SQUARE_WIDTH
            if _far((gx, gy), goals, radii):
                break
        else:
            raise _aahp.ScenarioError(f"square_crossing: no room for {n_humans} goals (seed {seed})")
        starts.append((px, py))
        goals.append((gx, gy))
        radii.append(HUMAN_RADIUS)
        humans.append((px, py, gx, gy))
    return _benchmark_scenario("square_crossing", seed, humans, policy, sees_robot, sensing, **fields)


def crowd_rooms(seed: int, n_humans: int = 5, policy: str = "orca", sees_robot: bool = False, sensing: str = "world",
                data_dir: Any = None) -> Scenario:
    """An ORCA crowd on a real building map: problem ``seed`` of ``random_scenarios("rosmaps",
    ...)`` (its map, start, goal and robot; maps from ``random_maps.data_dir()``) with
    ``n_humans`` humans (discs of 0.25-0.3 m, 0.5-1.0 m/s) that walk once from a free point to
    another, 2-15 m apart and within 4 m of the robot's route, along the map's A* route between
    them (their via points: ORCA does not plan round walls).

    >>> sc = crowd_rooms(0)
    >>> len(sc.movers), sc.movers[0].policy
    (5, 'orca')
    """
    _check("crowd_rooms", n_humans, policy, sees_robot, sensing)
    # A problem whose map cannot hold the crowd (the 5 m TurtleBot3 sandbox, for 5 humans 0.8 m
    # apart, 2-15 m from their goals) gives way to the next problem drawn from the same seed.
    for k in range(8):
        base, path = _rosmap_problem(seed if k == 0 else 1_000_000 + 8 * seed + k, data_dir)
        sc = _crowd_on(base, path, seed, n_humans, policy, sees_robot, sensing)
        if sc is not None:
            return sc
    raise _aahp.ScenarioError(f"crowd_rooms: no valid layout for seed {seed}")


def _crowd_on(base: Scenario, path: str, seed: int, n_humans: int, policy: str, sees_robot: bool,
              sensing: str) -> Scenario | None:
    world = base.world
    ref = np.asarray(base.reference_path().path)
    for attempt in range(100):
        rng = random.Random(f"aahp/crowd_rooms/{seed}/{attempt}")
        movers: list[Mover] = []
        for _ in range(400):
            if len(movers) == n_humans:
                break
            a, b = np.array(_free_point(path, rng)), np.array(_free_point(path, rng))
            if not 2.0 <= math.dist(a, b) <= 15.0 or math.dist(a, base.start[:2]) < 1.5 or math.dist(b, base.goal) < 1.0:
                continue
            if min(np.hypot(*(ref - a).T).min(), np.hypot(*(ref - b).T).min()) > 4.0:
                continue
            if (np.asarray(world.clearance(np.array([a, b]))) < 0.5).any():
                continue
            if any(math.dist(a, (m.shape.cx, m.shape.cy)) < 0.8 for m in movers if isinstance(m.shape, Circle)):  # pragma: no branch
                continue
            try:
                route = np.asarray(Scenario(world, (float(a[0]), float(a[1]), 0.0), (float(b[0]), float(b[1])),
                                            robot_radius=0.3).reference_path().path)
            except _aahp.AahpError:
                continue
            via = [(float(x), float(y)) for x, y in route[1:-1]]
            movers.append(Mover(Circle(float(a[0]), float(a[1]), rng.uniform(0.25, 0.3)), waypoints=via,
                                goal=(float(b[0]), float(b[1])), policy=policy, speed=rng.uniform(0.5, 1.0),
                                sees_robot=sees_robot, name=f"human {len(movers)}"))
        if len(movers) < n_humans:
            continue
        try:
            return dataclasses.replace(base, name=scenario_name("crowd_rooms", seed), movers=tuple(movers), sensing=sensing,
                                       description=f"{base.description}; {n_humans} {policy} humans")
        except _aahp.ScenarioError:
            continue  # a human starts on the robot
    return None


register_kind("circle_crossing", lambda seed, **kw: circle_crossing(seed, **kw), replace=True)
register_kind("square_crossing", lambda seed, **kw: square_crossing(seed, **kw), replace=True)
register_kind("crowd_rooms", lambda seed, **kw: crowd_rooms(seed, **kw), replace=True)

def crowd_planner() -> Any:
    """AAHP with the global stage's weights chosen for crowds on development seeds 0-99
    (``docs/crowds.md``): (0.9, 0.05, 0.05) for (distance to goal, rotation, scan safety); the
    default's equal thirds let the robot flee the crowd into open space and time out.

    >>> crowd_planner().global_weights
    (0.9, 0.05, 0.05)
    """
    from aahp.nav.planners import AAHP

    return AAHP(global_weights=(0.9, 0.05, 0.05), name="AAHP (crowd weights)")


__all__ = ["CROWD_SIZES", "circle_crossing", "crowd_planner", "crowd_rooms", "square_crossing"]
