"""Seeded random scenarios for studies: ``aahp.random_scenarios(kind, n, seed)``.

Every kind is a *generator*, a function ``(seed, **options) -> Scenario`` registered in
:data:`KINDS` (a plain dict: another module adds a kind with :func:`register_kind`). Map ``seed``
of a kind is always the same scenario, named ``f"{kind}-{seed:04d}"``; ``random_scenarios(kind, n,
seed)`` is maps ``seed, seed + 1, ..., seed + n - 1``, so a longer study extends a shorter one.

Kinds (pictures in ``docs/img/random_<kind>.png``, drawn by ``aahp plot maps --kind KIND``):

- ``boxes``: 6-12 axis-aligned blocks of 5-20 m on a 100 x 100 m map;
- ``clutter``: 25-45 discs (r 1-3.5 m) and triangles (2-5 m) on the same map;
- ``corridors``: 2-4 walls across the map, each with one 6-12 m gap;
- ``movingai``: start/goal pairs of the MovingAI benchmark problems (``.scen``) on the maps in
  ``aahp/data/movingai`` (shipped with the package) at 0.5 m per cell, for a robot of radius
  0.2-0.3 m;
- ``rosmaps``: random start/goal pairs (uniform over the free cells, 5-40 m apart; on a small map
  at least 40% of its free area's diagonal) on the ROS maps in ``aahp/data/rosmaps`` (shipped with
  the package; those with cells of at most the 0.5 m step), same robot.

:mod:`aahp.dynamic_worlds` adds the changing worlds: ``dynamic`` (rooms with walkers and boxes
the map does not know), ``corridor_crossing`` and ``rosmap_walkers`` (the ``rosmaps`` problems
with walkers on A* routes of the map and a box on the robot's route).

The three synthetic kinds use the paper's robot (r = 1 m, R = 2 m; every other field the
:class:`~aahp.Scenario` default), start at ``(5, 5)`` heading 45 degrees and goal ``(95, 95)``.
Every scenario returned has a path: a layout whose goal is unreachable on the A* grid (or whose
start or goal is in collision) is redrawn from the next attempt of the same seed, so ``boxes-0042``
is always the same reachable map. The fixed-world kinds read their maps from the copies shipped
inside the package (:data:`SHIPPED_DATA`, sources and licences in its ``SOURCES.md`` files);
``data_dir=`` or the ``AAHP_DATA`` environment variable point them at another directory holding
``movingai/`` and ``rosmaps/``.

>>> [sc.name for sc in random_scenarios("boxes", 3, seed=40)]
['boxes-0040', 'boxes-0041', 'boxes-0042']
>>> random_scenarios("boxes", 1, seed=42)[0].world.obstacles == random_scenario("boxes", 42).world.obstacles
True
"""

from __future__ import annotations

import dataclasses
import functools
import math
import operator
import os
import random
import re
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

from aahp import _aahp
from aahp.worlds.scenario import Scenario
from aahp.worlds.world import Circle, Obstacle, Polygon, Rect, World

__all__ = [
    "KINDS",
    "SHIPPED_DATA",
    "data_dir",
    "parse_name",
    "random_scenario",
    "random_scenarios",
    "register_kind",
    "robot_scenario",
    "scenario_name",
]

#: A generator: ``(seed, **options) -> Scenario``, deterministic in ``seed``.
Generator = Callable[..., Scenario]

SIZE = 100.0
START = (5.0, 5.0, math.pi / 4)
GOAL = (95.0, 95.0)
#: Layouts tried per seed before giving up (a kind that never yields a reachable map is a bug).
MAX_ATTEMPTS = 1000


# ---- the synthetic kinds (the generators of benches/python/study.py) -------------------------------


def _clear_of_endpoints(ob: Obstacle, margin: float = 4.0) -> bool:
    # A world much larger than the map, so that only the obstacle counts.
    w = World(size=(3 * SIZE, 3 * SIZE), origin=(-SIZE, -SIZE), obstacles=[ob])
    c = w.clearance(np.array([START[:2], GOAL]))
    return bool((np.asarray(c) > margin).all())


def _boxes(rng: random.Random) -> list[Obstacle]:
    obs: list[Obstacle] = []
    n = rng.randint(6, 12)
    while len(obs) < n:
        x, y = rng.uniform(5, 90), rng.uniform(5, 90)
        ob = Rect(x, y, min(x + rng.uniform(5, 20), 99), min(y + rng.uniform(5, 20), 99))
        if _clear_of_endpoints(ob):
            obs.append(ob)
    return obs


def _clutter(rng: random.Random) -> list[Obstacle]:
    obs: list[Obstacle] = []
    n = rng.randint(25, 45)
    while len(obs) < n:
        x, y = rng.uniform(5, 95), rng.uniform(5, 95)
        ob: Obstacle
        if rng.random() < 0.7:
            ob = Circle(x, y, rng.uniform(1.0, 3.5))
        else:
            s = rng.uniform(2, 5)
            a = rng.uniform(0, 2 * math.pi)
            ob = Polygon(
                tuple((x + s * math.cos(a + k * 2 * math.pi / 3), y + s * math.sin(a + k * 2 * math.pi / 3)) for k in range(3))
            )
        if _clear_of_endpoints(ob):
            obs.append(ob)
    return obs


def _corridors(rng: random.Random) -> list[Obstacle]:
    obs: list[Obstacle] = []
    n = rng.randint(2, 4)
    for k in range(n):
        y = 15 + (k + 0.5) * 70 / n + rng.uniform(-4, 4)
        gap = rng.uniform(6, 12)
        gx = rng.uniform(8, 92 - gap)
        if gx > 0.5:
            obs.append(Rect(0.5, y, gx, y + 2))
        if gx + gap < 99.5:
            obs.append(Rect(gx + gap, y, 99.5, y + 2))
    return obs


def _attempts(kind: str, seed: int) -> Iterator[tuple[int, random.Random]]:
    """The random streams of map ``seed`` of ``kind``: one per attempt, independent across kinds
    (a string seed goes through SHA-512, so it is the same on every platform and run)."""
    for attempt in range(MAX_ATTEMPTS):
        yield attempt, random.Random(f"aahp/{kind}/{seed}/{attempt}")
    raise _aahp.ScenarioError(f"{kind}: no reachable layout for seed {seed} in {MAX_ATTEMPTS} attempts")


def _reachable(sc: Scenario) -> bool:
    try:
        sc.reference_path()
    except _aahp.UnreachableError:
        return False
    return True


def _synthetic(kind: str, layout: Callable[[random.Random], list[Obstacle]], text: str) -> Generator:
    def generate(seed: int) -> Scenario:
        for attempt, rng in _attempts(kind, seed):
            world = World(size=(SIZE, SIZE), obstacles=layout(rng))
            sc = Scenario(
                world=world,
                start=START,
                goal=GOAL,
                name=scenario_name(kind, seed),
                description=f"random {kind} map, seed {seed}, attempt {attempt}: {text}",
            )
            if _reachable(sc):
                return sc
        raise AssertionError("unreachable")  # pragma: no cover - _attempts raises first

    generate.__name__ = kind
    generate.__doc__ = f"Map ``seed`` of kind {kind!r}: {text}."
    return generate


# ---- fixed real worlds ------------------------------------------------------------------------------

#: Robot radius range (m) of the fixed-world kinds, drawn per scenario.
ROBOT_RADII = (0.2, 0.3)
#: Lidar range (m) of the fixed-world kinds (a 2D lidar such as the TurtleBot's LDS-01).
LIDAR_RANGE = 3.5
#: Step length (m) of the fixed-world kinds.
STEP_LENGTH = 0.5
#: Metres per MovingAI cell: the benchmark's agent fills one cell, about the robot's diameter.
MOVINGAI_CELL = 0.5
#: Start-goal distance range (m) on the fixed worlds: long enough to need planning, short enough
#: for a study of many episodes.
PAIR_DISTANCE = (5.0, 40.0)


#: The maps shipped inside the package (``movingai/`` and ``rosmaps/``, each with a ``SOURCES.md``
#: giving every file's source, licence and sha256): the default data directory.
SHIPPED_DATA = Path(__file__).resolve().parents[1] / "data"


def data_dir(path: str | os.PathLike[str] | None = None) -> Path:
    """The data directory of the fixed-world kinds: ``path``, else ``$AAHP_DATA``, else the
    copies shipped inside the package (:data:`SHIPPED_DATA`).

    >>> data_dir("/tmp").name
    'tmp'
    >>> data_dir() == SHIPPED_DATA or "AAHP_DATA" in __import__("os").environ
    True
    >>> sorted(p.name for p in (SHIPPED_DATA / "rosmaps").glob("*.yaml"))
    ['TenByTen.yaml', 'depot.yaml', 'tb3_sandbox.yaml', 'warehouse.yaml']
    """
    if path is not None:
        return Path(path)
    env = os.environ.get("AAHP_DATA")
    if env:
        return Path(env)
    return SHIPPED_DATA


_data_root = data_dir  # for the generators, whose option of that name hides the function


def _cell(world: World) -> float:
    """The map's cell size (0 for a world of shapes)."""
    return float(world.grid.resolution) if world.grid is not None else 0.0


def _files(kind: str, sub: str, pattern: str, root: str | os.PathLike[str] | None) -> list[Path]:
    d = data_dir(root) / sub
    files = sorted(d.glob(pattern)) if d.is_dir() else []
    if not files:
        raise _aahp.ScenarioError(
            f"{kind}: no {pattern} files in {d}; pass data_dir= or set AAHP_DATA to a directory "
            "holding movingai/ and rosmaps/ (unset, the maps shipped in the package are used)"
        )
    return files


def robot_scenario(
    world: World,
    start: tuple[float, float, float] | Any,
    goal: tuple[float, float] | Any,
    *,
    radius: float,
    lidar_range: float = LIDAR_RANGE,
    step_length: float | None = STEP_LENGTH,
    **fields: Any,
) -> Scenario:
    """A scenario for a real robot of ``radius`` with a lidar of ``lidar_range`` and steps of
    ``step_length`` (:meth:`aahp.Scenario.for_robot`; ``fields`` override any scenario field).

    >>> w = World(size=(10, 6), obstacles=[Rect(4, 0, 5, 4)])
    >>> robot_scenario(w, (1, 1, 0), (9, 1), radius=0.2, name="demo").name
    'demo'
    """
    return Scenario.for_robot(world, start, goal, radius=radius, lidar_range=lidar_range, step_length=step_length, **fields)


def _heading(sc: Scenario) -> float:
    """Direction of the first leg of the A* path (the robot starts facing its way)."""
    p = np.asarray(sc.reference_path().path)
    d = p[1] - p[0] if len(p) > 1 else np.asarray(sc.goal) - p[0]
    return math.atan2(float(d[1]), float(d[0]))


def _with_heading(sc: Scenario) -> Scenario:
    x, y, _ = sc.start
    return dataclasses.replace(sc, start=(x, y, _heading(sc)))


def _pick(maps: list[Path], kind: str, seed: int) -> Path:
    """The map of seed ``seed``: uniform over the maps, fixed before the start/goal attempts (so
    every map gets its share, however hard its problems are to draw)."""
    return maps[random.Random(f"aahp/{kind}/{seed}/map").randrange(len(maps))]


@functools.lru_cache(maxsize=16)
def _movingai_world(path: str) -> World:
    return World.from_movingai(path, cell_size=MOVINGAI_CELL)


@functools.lru_cache(maxsize=16)
def _movingai_pairs(path: str) -> tuple[tuple[int, int, int, int, float], ...]:
    """The ``.scen`` problems ``(sx, sy, gx, gy, optimal length in cells)`` in the distance range."""
    lo, hi = (d / MOVINGAI_CELL for d in PAIR_DISTANCE)
    out = []
    for line in Path(path).read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) == 9 and lo <= float(f[8]) <= hi:
            out.append((int(f[4]), int(f[5]), int(f[6]), int(f[7]), float(f[8])))
    return tuple(out)


def _movingai(seed: int, data_dir: str | os.PathLike[str] | None = None) -> Scenario:
    """Map ``seed`` of kind ``"movingai"``: a benchmark problem on one of the MovingAI maps."""
    maps = [p for p in _files("movingai", "movingai", "*.map", data_dir) if p.with_name(p.name + ".scen").is_file()]
    m = _pick(maps, "movingai", seed)
    pairs = _movingai_pairs(str(m.with_name(m.name + ".scen")))
    for attempt, rng in _attempts("movingai", seed):
        if not pairs:
            raise _aahp.ScenarioError(f"movingai: {m.name}.scen has no problem of {PAIR_DISTANCE[0]}-{PAIR_DISTANCE[1]} m")
        sx, sy, gx, gy, opt = rng.choice(pairs)
        r = rng.uniform(*ROBOT_RADII)
        c = MOVINGAI_CELL
        try:
            sc = robot_scenario(
                _movingai_world(str(m)),
                ((sx + 0.5) * c, (sy + 0.5) * c, 0.0),
                ((gx + 0.5) * c, (gy + 0.5) * c),
                radius=r,
                name=scenario_name("movingai", seed),
                description=f"{m.name} at {c} m/cell, problem ({sx}, {sy}) -> ({gx}, {gy}) "
                f"(optimum {opt:.1f} cells), r = {r:.3f} m, attempt {attempt}",
            )
        except _aahp.ScenarioError:  # start or goal too close to a wall for this robot
            continue
        if _reachable(sc):
            return _with_heading(sc)
    raise AssertionError("unreachable")  # pragma: no cover


@functools.lru_cache(maxsize=16)
def _ros_world(path: str) -> World:
    return World.from_ros_map(path)


@functools.lru_cache(maxsize=16)
def _free_cells(path: str) -> np.ndarray:
    g = _ros_world(path).grid
    return np.argwhere(~np.asarray(g.occupied)) if g is not None else np.zeros((0, 2), dtype=np.int64)


@functools.lru_cache(maxsize=16)
def _shortest(path: str) -> float:
    """Least start-goal distance on a ROS map: 5 m, or 40% of the diagonal of the free cells'
    bounding box on a small map (the TurtleBot3 sandbox is a 5 m arena)."""
    g = _ros_world(path).grid
    cells = _free_cells(path)
    if g is None or not len(cells):  # pragma: no cover
        return PAIR_DISTANCE[0]
    extent = (cells.max(axis=0) - cells.min(axis=0) + 1) * g.resolution
    return min(PAIR_DISTANCE[0], 0.4 * float(np.hypot(*extent)))


def _free_point(path: str, rng: random.Random) -> tuple[float, float]:
    """A uniformly random point of the map's free cells (most of a ROS map is unknown space)."""
    g = _ros_world(path).grid
    cells = _free_cells(path)
    if g is None or not len(cells):  # pragma: no cover - every shipped ROS map is a grid with free cells
        x0, y0, x1, y1 = _ros_world(path).bounds
        return (rng.uniform(x0, x1), rng.uniform(y0, y1))
    row, col = cells[rng.randrange(len(cells))]
    res, (ox, oy) = g.resolution, g.origin
    return (ox + (col + rng.random()) * res, oy + (row + rng.random()) * res)


def _rosmaps(seed: int, data_dir: str | os.PathLike[str] | None = None) -> Scenario:
    """Map ``seed`` of kind ``"rosmaps"``: a random start/goal pair on one of the ROS maps."""
    return _rosmap_problem(seed, data_dir)[0]


def _rosmap_problem(seed: int, data_dir: str | os.PathLike[str] | None = None) -> tuple[Scenario, str]:
    """Map ``seed`` of kind ``"rosmaps"`` and the path of its map file."""
    # Maps whose cells are coarser than the robot's steps are left out: a 0.5 m step across 1 m
    # cells (TenByTen, a 10 x 10 m unit-test map) is not a map a robot of this size would use.
    maps = [m for m in _files("rosmaps", "rosmaps", "*.yaml", data_dir) if _cell(_ros_world(str(m))) <= STEP_LENGTH]
    if not maps:
        raise _aahp.ScenarioError(f"rosmaps: no map in {_data_root(data_dir) / 'rosmaps'} has cells of at most {STEP_LENGTH} m")
    m = _pick(maps, "rosmaps", seed)
    world = _ros_world(str(m))
    for attempt, rng in _attempts("rosmaps", seed):
        r = rng.uniform(*ROBOT_RADII)
        pts = [_free_point(str(m), rng) for _ in range(2)]
        d = math.dist(*pts)
        if not _shortest(str(m)) <= d <= PAIR_DISTANCE[1]:
            continue
        # A margin of 0.1 m over the radius: a start touching a wall is not a useful problem.
        if (np.asarray(world.clearance(np.asarray(pts))) <= r + 0.1).any():
            continue
        (sx, sy), goal = pts
        sc = robot_scenario(
            world,
            (sx, sy, 0.0),
            goal,
            radius=r,
            name=scenario_name("rosmaps", seed),
            description=f"{m.stem}: ({sx:.2f}, {sy:.2f}) -> ({goal[0]:.2f}, {goal[1]:.2f}), r = {r:.3f} m, attempt {attempt}",
        )
        if _reachable(sc):
            return _with_heading(sc), str(m)
    raise AssertionError("unreachable")  # pragma: no cover


# ---- the registry -----------------------------------------------------------------------------------

#: The kinds, by name: ``(seed, **options) -> Scenario``.
KINDS: dict[str, Generator] = {
    "boxes": _synthetic("boxes", _boxes, "6-12 random blocks of 5-20 m"),
    "clutter": _synthetic("clutter", _clutter, "25-45 discs and triangles"),
    "corridors": _synthetic("corridors", _corridors, "2-4 walls across the map, each with one 6-12 m gap"),
    "movingai": _movingai,
    "rosmaps": _rosmaps,
}


def register_kind(name: str, generator: Generator, *, replace: bool = False) -> None:
    """Add a kind: ``generator(seed, **options)`` must return the same :class:`Scenario` for the
    same seed, named ``scenario_name(name, seed)``.

    >>> register_kind("boxes", KINDS["boxes"])
    Traceback (most recent call last):
    ...
    ValueError: kind 'boxes' is already registered (pass replace=True)
    """
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise ValueError(f"kind names are lower-case identifiers, got {name!r}")
    if name in KINDS and not replace:
        raise ValueError(f"kind {name!r} is already registered (pass replace=True)")
    KINDS[name] = generator


def scenario_name(kind: str, seed: int) -> str:
    """The name of map ``seed`` of ``kind``.

    >>> scenario_name("boxes", 42)
    'boxes-0042'
    """
    return f"{kind}-{seed:04d}"


def parse_name(name: str) -> tuple[str, int | None]:
    """``(kind, seed)`` of a random scenario's name; ``(name, None)`` for any other name.

    >>> parse_name("clutter-0007"), parse_name("factory")
    (('clutter', 7), ('factory', None))
    """
    m = re.fullmatch(r"([a-z][a-z0-9_]*)-(\d+)", name)
    if m and m.group(1) in KINDS:
        return m.group(1), int(m.group(2))
    return name, None


def _generator(kind: str) -> Generator:
    try:
        return KINDS[kind]
    except (KeyError, TypeError):
        raise _aahp.ScenarioError(f"unknown kind {kind!r}; known: {', '.join(KINDS)}") from None


def random_scenario(kind: str, seed: int, **options: Any) -> Scenario:
    """Map ``seed`` of ``kind`` (see the module docs for the kinds).

    Parameters
    ----------
    kind : str
        A key of :data:`KINDS`.
    seed : int
        Non-negative map seed.
    **options
        Passed to the generator (``data_dir`` for ``"movingai"`` and ``"rosmaps"``).

    >>> random_scenario("corridors", 3).name
    'corridors-0003'
    """
    gen = _generator(kind)
    s = _seed(seed, "seed")
    return gen(s, **options)


def random_scenarios(kind: str, n: int, seed: int = 0, **options: Any) -> list[Scenario]:
    """``n`` seeded random scenarios of ``kind``: maps ``seed .. seed + n - 1``.

    Parameters
    ----------
    kind : {"boxes", "clutter", "corridors", "movingai", "rosmaps"} or another registered kind
    n : int
        How many (``>= 0``).
    seed : int
        First map seed (``>= 0``).
    **options
        Passed to the generator (``data_dir`` for the fixed worlds).

    Returns
    -------
    list of Scenario
        Named ``f"{kind}-{seed:04d}"``; every one has a path on its A* grid.

    Raises
    ------
    ScenarioError
        For an unknown kind (the message lists the known ones), or a fixed-world kind whose data
        directory is missing.

    >>> scs = random_scenarios("clutter", 2, seed=7)
    >>> [s.name for s in scs], len(scs[0].world.obstacles) >= 25
    (['clutter-0007', 'clutter-0008'], True)
    """
    gen = _generator(kind)
    k = _seed(n, "n")
    s = _seed(seed, "seed")
    return [gen(s + i, **options) for i in range(k)]


def _seed(v: Any, name: str) -> int:
    try:
        k = operator.index(v)
    except TypeError:
        raise _aahp.InvalidValueError(f"{name} must be an integer, got {v!r}") from None
    if k < 0:
        raise _aahp.InvalidValueError(f"{name} must be >= 0, got {k}")
    return k
