"""``aahp.grid.astar``: optimal on every MovingAI benchmark scenario, valid paths, ``None`` when
unreachable, and the binding contract (input rules, exceptions, no panics, GIL-free threads).

The MovingAI maps and scenarios shipped in ``aahp/data/movingai`` are parsed here independently of
the package's readers (see ``SOURCES.md`` there for their origin).
"""

from __future__ import annotations

import doctest
import heapq
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import aahp
from aahp import grid
from aahp.random_maps import SHIPPED_DATA

MOVINGAI = SHIPPED_DATA / "movingai"
MAPS = sorted(p.name for p in MOVINGAI.glob("*.map"))
SQRT2 = math.sqrt(2.0)
SETTINGS = settings(derandomize=True, max_examples=200, deadline=None, database=None)


# ---- MovingAI files, parsed independently ---------------------------------------------------------


def load_map(path: Path) -> np.ndarray:
    """A MovingAI ``.map`` as a bool (height, width) array, True = blocked (``.``, ``G``, ``S`` free)."""
    lines = path.read_bytes().decode("ascii").splitlines()  # CRLF tolerated
    assert lines[0].strip() == "type octile"
    header = dict(line.split() for line in lines[1:3])
    height, width = int(header["height"]), int(header["width"])
    assert lines[3].strip() == "map"
    rows = [line.rstrip("\r") for line in lines[4 : 4 + height]]
    assert len(rows) == height and all(len(r) == width for r in rows), path
    chars = np.array([list(r) for r in rows])
    return ~np.isin(chars, [".", "G", "S"])


class Scenario(NamedTuple):
    start: tuple[int, int]  # (row, col)
    goal: tuple[int, int]
    optimal: float
    tol: float  # see scen_tolerance


def scen_tolerance(text: str) -> float:
    """How far a ``.scen`` optimal length may lie from the exact octile length.

    The benchmark generator keeps lengths as float32 (relative rounding 2^-24; we allow two such
    units, ``2^-23``) and prints them either with 8 decimals (``Berlin_*``) or with 6 significant
    digits and trailing zeros dropped (the C++ stream default: ``778.71`` means ``778.710``), which
    adds half a unit of the last digit printed. For example ``8room_000`` lists 489.764 for the
    exact 354 + 96 sqrt 2 = 489.76450199 (float32 489.764496, printed 489.764).
    """
    value = float(text)
    decimals = len(text.split(".")[1]) if "." in text else 0
    if value >= 1.0:
        decimals = max(decimals, 5 - math.floor(math.log10(value)))
    return 0.5 * 10.0**-decimals + value * 2.0**-23


def load_scen(path: Path, shape: tuple[int, int]) -> list[Scenario]:
    lines = path.read_text().splitlines()
    assert lines[0].split() == ["version", "1"]
    out = []
    for line in lines[1:]:
        if not line.strip():
            continue
        _bucket, _map, width, height, sx, sy, gx, gy, opt = line.split()
        assert (int(height), int(width)) == shape
        # x = column, y = row, row 0 = first map line.
        out.append(Scenario((int(sy), int(sx)), (int(gy), int(gx)), float(opt), scen_tolerance(opt)))
    return out


# ---- reference checks -----------------------------------------------------------------------------


def check_path(occupied: np.ndarray, path: np.ndarray, start: Any, goal: Any) -> float:
    """Assert the path rules (endpoints, free cells, adjacent steps, no corner cut); its length."""
    assert path.dtype == np.int64 and path.ndim == 2 and path.shape[1] == 2 and len(path) >= 1
    assert tuple(path[0]) == tuple(start) and tuple(path[-1]) == tuple(goal)
    rows, cols = occupied.shape
    assert ((path >= 0) & (path < [rows, cols])).all()
    assert not occupied[path[:, 0], path[:, 1]].any(), "path crosses an occupied cell"
    step = np.diff(path, axis=0)
    assert (np.abs(step).max(axis=1, initial=1) == 1).all(), "non-adjacent consecutive cells"
    diagonal = (step != 0).all(axis=1)
    prev = path[:-1][diagonal]
    nxt = path[1:][diagonal]
    assert not occupied[prev[:, 0], nxt[:, 1]].any(), "diagonal step cuts a corner"
    assert not occupied[nxt[:, 0], prev[:, 1]].any(), "diagonal step cuts a corner"
    return float((len(step) - diagonal.sum()) + diagonal.sum() * SQRT2)


def dijkstra(occupied: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> float | None:
    """Plain Dijkstra on the same 8-connected, no-corner-cutting graph (the reference)."""
    rows, cols = occupied.shape

    def free(r: int, c: int) -> bool:
        return 0 <= r < rows and 0 <= c < cols and not occupied[r, c]

    dist = {start: 0.0}
    heap = [(0.0, start)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == goal:
            return d
        if d > dist[(r, c)]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if (dr, dc) == (0, 0) or not free(r + dr, c + dc):
                    continue
                if dr and dc and not (free(r + dr, c) and free(r, c + dc)):
                    continue
                nd = d + (SQRT2 if dr and dc else 1.0)
                if nd < dist.get((r + dr, c + dc), math.inf):
                    dist[(r + dr, c + dc)] = nd
                    heapq.heappush(heap, (nd, (r + dr, c + dc)))
    return None


def solve(occupied: Any, start: Any, goal: Any) -> tuple[np.ndarray, float]:
    """``grid.astar`` where a path must exist."""
    found = grid.astar(occupied, start, goal)
    assert found is not None, (start, goal)
    return found


# ---- MovingAI benchmarks: every scenario of every map ---------------------------------------------


def test_all_benchmark_maps_are_present() -> None:
    assert MAPS == ["8room_000.map", "Berlin_0_256.map", "arena.map", "den312d.map", "lak303d.map"]
    for name in MAPS:
        assert (MOVINGAI / f"{name}.scen").is_file()


@pytest.mark.parametrize("name", MAPS)
def test_cost_equals_scen_optimal_for_every_scenario(name: str) -> None:
    occupied = load_map(MOVINGAI / name)
    scenarios = load_scen(MOVINGAI / f"{name}.scen", occupied.shape)
    assert len(scenarios) > 100
    worst = 0.0
    for sc in scenarios:
        found = grid.astar(occupied, sc.start, sc.goal)
        assert found is not None, sc
        path, cost = found
        assert isinstance(cost, float)
        assert abs(cost - sc.optimal) <= sc.tol, (sc, cost)
        assert abs(check_path(occupied, path, sc.start, sc.goal) - cost) < 1e-9, sc
        worst = max(worst, abs(cost - sc.optimal) / sc.tol)
    assert worst <= 1.0


def test_cost_equals_dijkstra_to_1e9_on_arena() -> None:
    # The .scen lengths carry 6 digits; an independent Dijkstra pins the costs far tighter.
    occupied = load_map(MOVINGAI / "arena.map")
    for sc in load_scen(MOVINGAI / "arena.map.scen", occupied.shape)[::2]:
        found = grid.astar(occupied, sc.start, sc.goal)
        assert found is not None
        assert found[1] == pytest.approx(dijkstra(occupied, sc.start, sc.goal), abs=1e-9), sc


def test_crlf_map_parses_like_lf() -> None:
    # Berlin_0_256.map has CRLF line ends: the same map with LF ends must give the same grid.
    raw = (MOVINGAI / "Berlin_0_256.map").read_bytes()
    assert b"\r\n" in raw
    lf = raw.replace(b"\r\n", b"\n").decode("ascii").splitlines()
    rows = np.array([list(line) for line in lf[4:]])
    np.testing.assert_array_equal(load_map(MOVINGAI / "Berlin_0_256.map"), ~np.isin(rows, list(".GS")))


# ---- small grids: validity, optimality, unreachable goals -------------------------------------


def test_straight_diagonal_and_start_equal_goal() -> None:
    free = np.zeros((6, 9), dtype=bool)
    path, cost = solve(free, (2, 0), (2, 8))
    assert path.tolist() == [[2, c] for c in range(9)] and cost == 8.0
    path, cost = solve(free, (5, 0), (0, 5))
    assert path.tolist() == [[5 - i, i] for i in range(6)] and cost == pytest.approx(5 * SQRT2, abs=1e-12)
    path, cost = solve(free, (3, 4), (3, 4))
    assert path.tolist() == [[3, 4]] and cost == 0.0
    assert path.dtype == np.int64 and path.shape == (1, 2)


def test_no_corner_cutting() -> None:
    occupied = np.array([[0, 1], [0, 0]], dtype=bool)
    path, cost = solve(occupied, (0, 0), (1, 1))
    assert path.tolist() == [[0, 0], [1, 0], [1, 1]] and cost == 2.0
    # Squeezing between two diagonal blocks is a corner cut: no path at all.
    assert grid.astar(np.array([[0, 1], [1, 0]], dtype=bool), (0, 0), (1, 1)) is None


def test_unreachable_goal_is_none() -> None:
    occupied = np.zeros((20, 30), dtype=bool)
    occupied[:, 15] = True
    assert grid.astar(occupied, (0, 0), (19, 29)) is None
    # An enclosed goal on a benchmark map.
    arena = load_map(MOVINGAI / "arena.map")
    free = np.argwhere(~arena)
    r, c = free[len(free) // 2]
    walled = arena.copy()
    walled[r - 1 : r + 2, c - 1 : c + 2] = True
    walled[r, c] = False
    start = tuple(int(v) for v in free[0])
    assert grid.astar(walled, start, (int(r), int(c))) is None
    assert grid.astar(walled, (int(r), int(c)), start) is None


@st.composite
def small_grids(draw: st.DrawFn) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    rows, cols = draw(st.integers(1, 12)), draw(st.integers(1, 12))
    density = draw(st.sampled_from([0.0, 0.2, 0.35, 0.5]))
    bits = draw(st.lists(st.floats(0, 1), min_size=rows * cols, max_size=rows * cols))
    occupied = (np.array(bits) < density).reshape(rows, cols)
    start = (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1)))
    goal = (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1)))
    occupied[start] = occupied[goal] = False
    return occupied, start, goal


@SETTINGS
@given(small_grids())
def test_matches_dijkstra_on_random_grids(case: tuple[np.ndarray, tuple[int, int], tuple[int, int]]) -> None:
    occupied, start, goal = case
    reference = dijkstra(occupied, start, goal)
    found = grid.astar(occupied, start, goal)
    if reference is None:
        assert found is None
    else:
        assert found is not None
        path, cost = found
        assert cost == pytest.approx(reference, abs=1e-9)
        assert check_path(occupied, path, start, goal) == pytest.approx(cost, abs=1e-9)


# ---- input rules ------------------------------------------------------------------------------


def test_accepted_inputs_give_the_same_path() -> None:
    arena = load_map(MOVINGAI / "arena.map")
    start, goal = (1, 11), (45, 40)
    expected_path, expected_cost = solve(arena, start, goal)
    variants = [
        arena.astype(np.uint8),
        arena.astype(np.int64),
        arena.astype(np.float32),
        arena.astype(np.float64),
        np.asfortranarray(arena),
        arena.tolist(),
        arena.astype(int).tolist(),
    ]
    for v in variants:
        path, cost = solve(v, start, goal)
        np.testing.assert_array_equal(path, expected_path)
        assert cost == expected_cost
    # Endpoints as lists, numpy integers and 1-D arrays.
    path, cost = solve(arena, [np.int32(1), 11], np.array([45, 40]))
    np.testing.assert_array_equal(path, expected_path)


def test_non_contiguous_views() -> None:
    base = np.zeros((40, 60), dtype=bool)
    base[::4, 3::5] = True
    view = base[::2, ::3]
    assert not view.flags.c_contiguous
    found, copied = grid.astar(view, (1, 0), (19, 19)), grid.astar(view.copy(), (1, 0), (19, 19))
    assert found is not None and copied is not None
    np.testing.assert_array_equal(found[0], copied[0])
    assert found[1] == copied[1]


@pytest.mark.parametrize(
    "occupied, words",
    [
        (np.zeros((3, 3, 3), dtype=bool), "2-D"),
        (np.zeros(5, dtype=bool), "2-D"),
        (np.bool_(False), "2-D"),
        ([[0, 1], [0]], "rectangular"),
        (np.zeros((0, 4), dtype=bool), "1x1"),
        (np.zeros((4, 0), dtype=bool), "1x1"),
        (np.array([[0, 2], [0, 0]]), "only 0 and 1"),
        (np.array([[0.0, 0.5], [0.0, 0.0]]), "only 0 and 1"),
        (np.array([[0.0, np.nan], [0.0, 0.0]]), "only 0 and 1"),
        (np.array([[0, -1], [0, 0]]), "only 0 and 1"),
        (np.array([["a", "b"], ["c", "d"]]), "dtype"),
        (np.array([[0j, 1j], [0j, 0j]]), "dtype"),
        (np.array([[None, 1], [0, 0]], dtype=object), "dtype"),
        ("..#.", "2-D"),
    ],
)
def test_bad_grids_raise_grid_error(occupied: Any, words: str) -> None:
    with pytest.raises(aahp.GridError, match=words):
        grid.astar(occupied, (0, 0), (0, 0))


def test_too_large_grid_is_rejected_before_copying() -> None:
    huge = np.broadcast_to(np.False_, (1 << 15, (1 << 13) + 1))  # a view: no memory behind it
    assert huge.size > grid.MAX_CELLS
    with pytest.raises(aahp.TooLargeError, match="exceeds the limit"):
        grid.astar(huge, (0, 0), (0, 1))


@pytest.mark.parametrize(
    "start, goal, words",
    [
        ((5, 0), (0, 0), r"start \(5, 0\) is outside the 5x6 grid"),
        ((0, 0), (0, 6), r"goal \(0, 6\) is outside the 5x6 grid"),
        ((-1, 0), (0, 0), r"start \(-1, 0\) is outside"),
        ((0, 0), (0, -3), r"goal \(0, -3\) is outside"),
        ((2**70, 0), (0, 0), "start .* outside"),
        ((2, 2), (0, 0), r"start \(2, 2\) is on an occupied cell"),
        ((0, 0), (2, 2), r"goal \(2, 2\) is on an occupied cell"),
        ((0, 0, 0), (0, 0), "start must be a"),
        ((0,), (0, 0), "start must be a"),
        (0, (0, 0), "start must be a"),
        ("ab", (0, 0), "start must be a"),
        ((0.0, 1.0), (0, 0), "start must be a"),
        ((True, 0), (0, 0), "start must be a"),
        ((0, 0), None, "goal must be a"),
        ((0, 0), np.zeros((1, 2), dtype=int), "goal must be a"),
    ],
)
def test_bad_endpoints_raise_endpoint_error(start: Any, goal: Any, words: str) -> None:
    occupied = np.zeros((5, 6), dtype=bool)
    occupied[2, 2] = True
    with pytest.raises(aahp.EndpointError, match=words):
        grid.astar(occupied, start, goal)


def test_errors_belong_to_the_tree() -> None:
    for cls in (aahp.GridError, aahp.EndpointError, aahp.TooLargeError):
        assert issubclass(cls, aahp.AahpError) and issubclass(cls, ValueError)


any_value = st.one_of(
    st.integers(-3, 3), st.floats(allow_nan=True), st.booleans(), st.none(), st.text(max_size=2)
)
any_endpoint = st.one_of(
    st.tuples(st.integers(-(2**65), 2**65), st.integers(-(2**65), 2**65)),
    st.tuples(st.integers(-2, 8), st.integers(-2, 8)),
    st.lists(any_value, max_size=3),
    any_value,
)


@SETTINGS
@given(
    st.lists(st.lists(st.one_of(st.integers(-1, 2), st.booleans(), st.floats()), max_size=6), max_size=6),
    st.sampled_from([None, bool, np.int8, np.float64, object]),
    any_endpoint,
    any_endpoint,
)
def test_fuzzed_arguments_never_escape_the_tree(cells: Any, dtype: Any, start: Any, goal: Any) -> None:
    try:
        occupied: Any = cells if dtype is None else np.array(cells, dtype=dtype)
    except (TypeError, ValueError, OverflowError):
        occupied = cells
    try:
        found = grid.astar(occupied, start, goal)
    except aahp.AahpError:
        return  # any other exception (PanicException, TypeError, ...) fails the test
    if found is not None:
        a = np.asarray(occupied) != 0
        check_path(a, found[0], start, goal)


# ---- threads and docs -------------------------------------------------------------------------


def test_concurrent_threads_get_the_sequential_answers() -> None:
    maps = {name: load_map(MOVINGAI / name) for name in MAPS}
    jobs = []
    for name, occupied in maps.items():
        for sc in load_scen(MOVINGAI / f"{name}.scen", occupied.shape)[::97]:
            jobs.append((name, sc))

    def run(job: tuple[str, Scenario]) -> tuple[list[list[int]], float]:
        name, sc = job
        path, cost = solve(maps[name], sc.start, sc.goal)
        return path.tolist(), cost

    sequential = [run(job) for job in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        assert list(pool.map(run, jobs)) == sequential


def test_docstring_examples() -> None:
    failures, tried = doctest.testmod(grid, verbose=False)
    assert tried > 0 and failures == 0
