"""Changing worlds: the paper's motivating factory with workers and a pallet the map does not know,
people crossing a corridor, seeded random dynamic worlds (``random_scenarios("dynamic", ...)``),
and walkers on the real building maps (``random_scenarios("rosmap_walkers", ...)``).

Every generator is deterministic per seed (string seeds through SHA-512, as
:mod:`aahp.random_maps`), and :func:`scenario_to_toml` writes any shape-world scenario, movers and
unknown obstacles included, in the scenario file format (``docs/scenarios.md``).

>>> sc = corridor_crossing(3)
>>> len(sc.unknown), 4 <= len(sc.movers) <= 8
(2, True)
"""

from __future__ import annotations

import dataclasses
import math
import random
from typing import Any

import numpy as np

from aahp import _aahp
from aahp.worlds.dynamic import Mover
from aahp.studies.random_maps import _free_point, _reachable, _rosmap_problem, register_kind, scenario_name
from aahp.worlds.scenario import Scenario, scenario
from aahp.worlds.world import Circle, Obstacle, Polygon, Rect, World

#: Robot of the small-scale dynamic worlds: radius (m), lidar range (m), step (m).
SMALL_ROBOT = (0.25, 3.5, 0.5)


def _rng(kind: str, seed: int, attempt: int = 0) -> random.Random:
    """The stream of attempt ``attempt`` of map ``seed`` (as :mod:`aahp.random_maps` seeds them)."""
    return random.Random(f"aahp/{kind}/{seed}/{attempt}")


def _along(path: np.ndarray, u: float) -> np.ndarray:
    """The point a fraction ``u`` (0-1) of the way along the polyline ``path`` (k, 2)."""
    seg = np.hypot(*np.diff(path, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = u * cum[-1]
    k = min(max(int(np.searchsorted(cum, s, side="right")) - 1, 0), len(seg) - 1)
    return path[k] + (s - cum[k]) / max(seg[k], 1e-12) * (path[k + 1] - path[k])


def _clear_of(sc_start: tuple[float, float], sc_goal: tuple[float, float], p: tuple[float, float], margin: float) -> bool:
    return math.dist(p, sc_start) > margin and math.dist(p, sc_goal) > margin


def corridor_crossing(seed: int = 0, n_workers: int | None = None, n_boxes: int = 2, sensing: str = "scan") -> Scenario:
    """People crossing a 40 m x 5 m corridor, and ``n_boxes`` boxes the map does not know.

    ``n_workers`` (default: 4-8 from the seed) walkers of radius 0.25-0.3 m walk across the
    corridor and back at 0.5-1.2 m/s from random phases; the robot (0.25 m, 3.5 m lidar, 0.5 m
    steps, 360-degree scan) drives from one end to the other.
    """
    L, H = 40.0, 5.0
    r, lidar, step = SMALL_ROBOT
    start, goal = (1.5, H / 2), (L - 1.5, H / 2)
    for attempt in range(100):
        rng = _rng("corridor_crossing", seed, attempt)
        n = rng.randint(4, 8) if n_workers is None else int(n_workers)
        world = World(size=(L, H))
        boxes: list[Obstacle] = []
        while len(boxes) < n_boxes:
            w, h = rng.uniform(0.5, 1.2), rng.uniform(0.5, 1.5)
            x = rng.uniform(6.0, L - 6.0)
            y = rng.choice([0.0, H - h]) if rng.random() < 0.5 else rng.uniform(1.0, H - 1.0 - h)
            b = Rect(x, y, x + w, y + h)
            if all(abs(x - o.x0) > 3.0 for o in boxes if isinstance(o, Rect)):
                boxes.append(b)
        # The boxes alone, the border far off: the clearance of a walker's route from them.
        boxes_only = World(size=(L + 200.0, H + 200.0), origin=(-100.0, -100.0), obstacles=boxes)
        movers = []
        for i in range(n):
            for _ in range(100):
                rad = rng.uniform(0.25, 0.3)
                x = rng.uniform(5.0, L - 5.0)
                y0, y1 = rad + 0.05, H - rad - 0.05
                m = Mover(Circle(x, y0, rad), waypoints=[(x + rng.uniform(-1.0, 1.0), y1)], speed=rng.uniform(0.5, 1.2),
                          offset=rng.uniform(0.0, 2 * (y1 - y0)), name=f"walker {i}")
                # People walk round boxes, not through them: a route that passes through a box
                # (its disc within 5 cm of it) is drawn again. Before 2026-12-20 it was not, and
                # in 84 of 200 worlds a walker stepped out of a box the robot could not see into.
                if float(boxes_only.segment_clearance((x, y0), m.waypoints[0])) > rad + 0.05:
                    break
            movers.append(m)
        try:
            sc = Scenario.for_robot(world, (*start, 0.0), goal, radius=r, lidar_range=lidar, step_length=step,
                                    unknown=tuple(boxes), movers=tuple(movers), sensing=sensing,
                                    name=scenario_name("corridor_crossing", seed),
                                    description=f"corridor with {n} crossing walkers and {n_boxes} unknown boxes, seed {seed}")
        except _aahp.ScenarioError:
            continue  # a walker starts on the robot, or a box covers the start
        if _reachable(sc):
            return sc
    raise _aahp.ScenarioError(f"corridor_crossing: no valid layout for seed {seed}")


#: Aisles of the shipped factory map that workers walk: polylines (m).
FACTORY_AISLES = (
    ((28.6, 12.0), (28.6, 51.5)),            # block 1, between racks 1 and 2
    ((41.6, 12.0), (41.6, 51.5)),
    ((54.6, 12.0), (54.6, 51.5)),
    ((8.0, 55.0), (70.0, 55.0)),             # the main aisle between blocks 1 and 2
    ((14.0, 63.9), (48.0, 63.9)),            # block 2
    ((14.0, 76.9), (48.0, 76.9)),
    ((65.0, 10.0), (65.0, 92.0)),            # the main aisle between blocks 1-2 and 3
    ((82.6, 57.0), (82.6, 89.0)),            # block 3
    ((95.6, 57.0), (95.6, 89.0)),
    ((72.0, 52.0), (112.0, 52.0)),           # the aisle below block 3
)


def factory_workers(seed: int = 0, n_workers: int | None = None, sensing: str = "world") -> Scenario:
    """The paper's factory (``aahp.scenario("factory")``, at its scale: r = 1 m, R = 2 m) with
    6-10 workers (discs of 0.4 m) walking its aisles at 0.5-1.2 m/s, and a 2 m x 2 m pallet that
    is not on the map, dropped on the A* path."""
    base = scenario("factory")
    ref = np.asarray(base.reference_path().path)
    for attempt in range(100):
        rng = _rng("factory_workers", seed, attempt)
        n = rng.randint(6, 10) if n_workers is None else int(n_workers)
        px, py = _along(ref, rng.uniform(0.3, 0.6))
        pallet = Rect(px - 1.0, py - 1.0, px + 1.0, py + 1.0)
        aisles = rng.sample(FACTORY_AISLES, min(n, len(FACTORY_AISLES)))
        while len(aisles) < n:
            aisles.append(rng.choice(FACTORY_AISLES))
        movers = []
        for i, (a, b) in enumerate(aisles):
            L = math.dist(a, b)
            m = Mover(Circle(a[0], a[1], 0.4), waypoints=[b], speed=rng.uniform(0.5, 1.2),
                      offset=rng.uniform(0.0, 2 * L), name=f"worker {i}")
            movers.append(m)
        try:
            sc = dataclasses.replace(base, name="factory_workers" if seed == 0 else scenario_name("factory_workers", seed),
                                     description=f"the factory with {n} workers walking its aisles and a pallet not on the map, seed {seed}",
                                     unknown=(pallet,), movers=tuple(movers), sensing=sensing, paper={})
        except _aahp.ScenarioError:
            continue
        if world_clear(sc, sc.goal):
            return sc
    raise _aahp.ScenarioError(f"factory_workers: no valid layout for seed {seed}")


def world_clear(sc: Scenario, p: tuple[float, float]) -> bool:
    """Whether ``p`` is clear of the unknown obstacles by more than the robot radius."""
    if not sc.unknown:
        return True
    s = _aahp.Scene(sc.world._core, [o._flat() for o in sc.unknown])
    return float(s.clearance(*p)) > sc.robot_radius


DENSITIES = {"low": (2, 0), "medium": (5, 2), "high": (10, 3)}


def dynamic(seed: int, density: str | None = None, sensing: str = "scan") -> Scenario:
    """A random dynamic world: a 30 m x 20 m room with 3-6 blocks on the map, ``density``
    ("low": 2 walkers, no unknown box; "medium": 5 and 2; "high": 10 and 3; default: drawn from the
    seed) walkers on random routes, boxes not on the map, the small robot of
    :data:`SMALL_ROBOT` with scan sensing."""
    W, H = 30.0, 20.0
    r, lidar, step = SMALL_ROBOT
    for attempt in range(200):
        rng = _rng("dynamic", seed, attempt)
        dens = density or rng.choice(list(DENSITIES))
        if dens not in DENSITIES:
            raise _aahp.UnknownMethodError(f"density must be one of {sorted(DENSITIES)}, got {dens!r}")
        n_movers, n_boxes = DENSITIES[dens]
        start, goal = (1.5, rng.uniform(1.5, H - 1.5)), (W - 1.5, rng.uniform(1.5, H - 1.5))
        blocks: list[Obstacle] = []
        for _ in range(rng.randint(3, 6)):
            x, y = rng.uniform(4, W - 8), rng.uniform(1, H - 5)
            b = Rect(x, y, x + rng.uniform(1, 4), y + rng.uniform(1, 4))
            if _clear_of(start, goal, (0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1)), 4.0):
                blocks.append(b)
        world = World(size=(W, H), obstacles=blocks)
        boxes = []
        for _ in range(n_boxes):
            x, y = rng.uniform(5, W - 5), rng.uniform(2, H - 2)
            boxes.append(Rect(x, y, x + rng.uniform(0.4, 1.0), y + rng.uniform(0.4, 1.0)))
        movers = []
        for i in range(n_movers):
            a = (rng.uniform(3, W - 3), rng.uniform(1, H - 1))
            wps = [(rng.uniform(3, W - 3), rng.uniform(1, H - 1)) for _ in range(rng.randint(1, 3))]
            movers.append(Mover(Circle(a[0], a[1], rng.uniform(0.25, 0.3)), waypoints=wps, speed=rng.uniform(0.3, 1.0),
                                mode=rng.choice(["pingpong", "loop"]), offset=rng.uniform(0, 10), name=f"walker {i}"))
        try:
            sc = Scenario.for_robot(world, (*start, 0.0), goal, radius=r, lidar_range=lidar, step_length=step,
                                    unknown=tuple(boxes), movers=tuple(movers), sensing=sensing,
                                    name=scenario_name("dynamic", seed),
                                    description=f"random dynamic room ({dens}: {n_movers} walkers, {n_boxes} unknown boxes), seed {seed}")
        except _aahp.ScenarioError:
            continue
        if _reachable(sc) and world_clear(sc, sc.goal):
            return sc
    raise _aahp.ScenarioError(f"dynamic: no valid layout for seed {seed}")


#: ``rosmap_walkers``' target look-ahead past the walkers (s): the crowd kinds' value. On development
#: seeds 0-299 it reached 265 goals with 30 collision episodes against 255 and 38 with none; 4 s did
#: as well (265, 26), 2 s less well on seeds 0-99 (``docs/dynamic.md``, "Aiming past the walkers").
LEAD_TIME = 3.0


def rosmap_walkers(seed: int, n_walkers: int | None = None, data_dir: Any = None, sensing: str = "scan") -> Scenario:
    """Walkers on a real building map: problem ``seed`` of ``random_scenarios("rosmaps", ...)``
    (the same map, start, goal and 0.2-0.3 m robot, with its 3.5 m, 360-ray lidar and 0.5 m
    steps) with ``n_walkers`` (default 2-6) people walking to and fro along A* routes of the map
    between free points within 4 m of the robot's route (discs of 0.25 m, 0.3-1.0 m/s), and a box of
    0.3-0.6 m that the map does not know dropped on the robot's A* route where the robot can
    still pass it (its centre clears the walls by its half-diagonal plus the robot's diameter
    plus 0.3 m; on maps with no such place, as the TurtleBot3 sandbox, there is no box). Scan
    sensing by default. The planner's target is turned out of the tracked walkers' way over
    ``lead_time`` 3 s, as in the crowd kinds (chosen on development seeds 0-299;
    ``docs/dynamic.md``, "Aiming past the walkers").

    >>> sc = rosmap_walkers(0)
    >>> 2 <= len(sc.movers) <= 6, len(sc.unknown), sc.sensing
    (True, 1, 'scan')
    """
    bad = isinstance(n_walkers, bool) or not isinstance(n_walkers, int) or not 0 <= n_walkers <= 20
    if n_walkers is not None and bad:
        raise _aahp.InvalidValueError(f"n_walkers: must be an integer in [0, 20] or None, got {n_walkers!r}")
    base, path = _rosmap_problem(seed, data_dir)
    world, r = base.world, base.robot_radius
    ref = np.asarray(base.reference_path().path)
    for attempt in range(100):
        rng = _rng("rosmap_walkers", seed, attempt)
        n = rng.randint(2, 6) if n_walkers is None else n_walkers
        movers: list[Mover] = []
        for _ in range(400):
            if len(movers) == n:
                break
            a, b = np.array(_free_point(path, rng)), np.array(_free_point(path, rng))
            if not 2.0 <= math.dist(a, b) <= 15.0 or math.dist(a, base.start[:2]) < 1.5:
                continue
            if min(np.hypot(*(ref - a).T).min(), np.hypot(*(ref - b).T).min()) > 4.0:  # near the robot's route
                continue
            if (np.asarray(world.clearance(np.array([a, b]))) < 0.4).any():
                continue
            try:
                route = Scenario(world, (float(a[0]), float(a[1]), 0.0), (float(b[0]), float(b[1])), robot_radius=0.3).reference_path().path
            except _aahp.AahpError:
                continue
            wps = [(float(x), float(y)) for x, y in np.asarray(route)[1:]]
            movers.append(Mover(Circle(float(a[0]), float(a[1]), 0.25), waypoints=wps, speed=rng.uniform(0.3, 1.0),
                                offset=rng.uniform(0.0, 10.0), name=f"walker {len(movers)}"))
        h = 0.5 * rng.uniform(0.3, 0.6)
        box = None
        for _ in range(40):
            cx, cy = _along(ref, rng.uniform(0.3, 0.7))
            if float(world.clearance((cx, cy))) >= h * math.sqrt(2) + 2 * r + 0.3:
                box = Rect(cx - h, cy - h, cx + h, cy + h)
                break
        try:
            what = f"{len(movers)} walkers, {'a box' if box else 'no box'} not on the map"
            sc = dataclasses.replace(base, name=scenario_name("rosmap_walkers", seed), unknown=(box,) if box else (),
                                     movers=tuple(movers), sensing=sensing, lead_time=LEAD_TIME,
                                     description=f"{base.description}; {what}")
        except _aahp.ScenarioError:
            continue
        if len(movers) == n and world_clear(sc, sc.goal):
            return sc
    raise _aahp.ScenarioError(f"rosmap_walkers: no valid layout for seed {seed}")


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def _shape_key(o: Obstacle) -> tuple[str, Any]:
    if isinstance(o, Rect):
        return "rect", [o.x0, o.y0, o.x1, o.y1]
    if isinstance(o, Circle):
        return "circle", [o.cx, o.cy, o.r]
    assert isinstance(o, Polygon)
    return "polygon", [list(p) for p in o.points]


def scenario_to_toml(sc: Scenario) -> str:
    """The scenario in the TOML file format (shape worlds only; grid worlds are map files).

    Only fields that differ from their defaults are written.

    >>> import tomllib
    >>> from aahp.scenario import scenario_from_dict
    >>> sc = factory_workers(0)
    >>> back = scenario_from_dict(tomllib.loads(scenario_to_toml(sc)))
    >>> back.world.obstacles == sc.world.obstacles, back.movers == sc.movers, back.unknown == sc.unknown
    (True, True, True)
    """
    if sc.world.grid is not None:
        raise _aahp.ScenarioError("scenario_to_toml: a grid world is saved as its map file; use a [map] table")
    from aahp.worlds.scenario import _SECTIONS

    lines = [f"name = {_fmt(sc.name)}", f"description = {_fmt(sc.description)}",
             f"start = {_fmt(list(sc.start))}", f"goal = {_fmt(list(sc.goal))}", "", "[world]",
             f"size = {_fmt(list(sc.world.size))}"]
    if sc.world.origin != (0.0, 0.0):
        lines.append(f"origin = {_fmt(list(sc.world.origin))}")
    groups: dict[str, list[Any]] = {"rects": [], "circles": [], "polygons": []}
    for o in sc.world.obstacles:
        k, v = _shape_key(o)
        groups[k + "s"].append(v)
    for k, v in groups.items():
        if v:
            lines.append(f"{k} = [\n" + "".join(f"    {_fmt(x)},\n" for x in v) + "]")
    defaults = {f.name: f.default for f in dataclasses.fields(Scenario)}
    for section, mapping in _SECTIONS.items():
        items = [(key, getattr(sc, attr)) for key, attr in mapping.items() if getattr(sc, attr) != defaults[attr]]
        if items:
            lines += ["", f"[{section}]"] + [f"{k} = {_fmt(v)}" for k, v in items]
    if sc.unknown:
        ug: dict[str, list[Any]] = {"rects": [], "circles": [], "polygons": []}
        for o in sc.unknown:
            k, v = _shape_key(o)
            ug[k + "s"].append(v)
        lines += ["", "[unknown]"] + [f"{k} = {_fmt(v)}" for k, v in ug.items() if v]
    for m in sc.movers:
        k, v = _shape_key(m.shape)
        lines += ["", "[[movers]]", f"name = {_fmt(m.name)}", f"{k} = {_fmt(v)}",
                  f"waypoints = {_fmt([list(p) for p in m.waypoints])}", f"speed = {_fmt(m.speed)}",
                  f"mode = {_fmt(m.mode)}", f"offset = {_fmt(m.offset)}"]
        if m.reactive:
            lines += [f"policy = {_fmt(m.policy)}", f"goal = {_fmt(list(m.goal))}", f"sees_robot = {_fmt(m.sees_robot)}"]
    if sc.paper:
        lines += ["", "[paper]"] + [f"{_fmt(k)} = {_fmt(list(v) if v else [])}" for k, v in sc.paper.items()]
    return "\n".join(lines) + "\n"


register_kind("dynamic", lambda seed, **kw: dynamic(seed, **kw), replace=True)
register_kind("corridor_crossing", lambda seed, **kw: corridor_crossing(seed, **kw), replace=True)
register_kind("rosmap_walkers", lambda seed, **kw: rosmap_walkers(seed, **kw), replace=True)

__all__ = ["DENSITIES", "FACTORY_AISLES", "SMALL_ROBOT", "corridor_crossing", "dynamic", "factory_workers", "scenario_to_toml"]
