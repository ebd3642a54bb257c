"""``aahp.random_scenarios``: deterministic per seed, every map reachable, the kinds as documented,
the fixed real worlds shipped in ``aahp/data``, and clear errors."""

from __future__ import annotations

import doctest
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import aahp
from aahp import random_maps
from aahp.random_maps import KINDS, parse_name, random_scenario, random_scenarios, register_kind

DATA = random_maps.SHIPPED_DATA  # the maps shipped inside the installed package
SYNTHETIC = ("boxes", "clutter", "corridors")


def layout(sc: aahp.Scenario) -> tuple:
    return (sc.name, sc.world.size, sc.world.obstacles, sc.start, sc.goal, sc.robot_radius)


@pytest.mark.parametrize("kind", SYNTHETIC)
def test_same_seed_same_map_and_a_longer_run_extends_a_shorter_one(kind):
    a = random_scenarios(kind, 4, seed=10)
    b = random_scenarios(kind, 2, seed=12)
    assert [s.name for s in a] == [f"{kind}-{i:04d}" for i in range(10, 14)]
    assert [layout(s) for s in a[2:]] == [layout(s) for s in b]
    assert layout(random_scenario(kind, 11)) == layout(a[1])
    assert len({s.world.obstacles for s in a}) == 4  # different seeds, different maps


def test_maps_do_not_depend_on_the_process_or_hash_seed():
    code = "from aahp.random_maps import random_scenario as r; print(repr(r('clutter', 3).world.obstacles[:3]))"
    outs = set()
    for hs in ("0", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": hs}
        outs.add(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout)
    assert outs == {repr(random_scenario("clutter", 3).world.obstacles[:3]) + "\n"}


@pytest.mark.parametrize("kind", SYNTHETIC)
def test_every_map_is_reachable_with_the_papers_robot(kind):
    for sc in random_scenarios(kind, 8, seed=0):
        assert sc.reference_path().grid_length > 0  # raises UnreachableError otherwise
        assert (sc.world.size, sc.start, sc.goal) == ((100.0, 100.0), (5.0, 5.0, math.pi / 4), (95.0, 95.0))
        assert (sc.robot_radius, sc.sensor_range) == (1.0, 2.0)
        assert sc.world.clearance(np.array([sc.start[:2], sc.goal])).min() > 4.0


def test_the_kinds_look_as_documented():
    for sc in random_scenarios("boxes", 10, seed=0):
        obs = sc.world.obstacles
        assert 6 <= len(obs) <= 12 and all(isinstance(o, aahp.Rect) for o in obs)
        assert all(o.width <= 20 and o.height <= 20 for o in obs)
    kinds = set()
    for sc in random_scenarios("clutter", 10, seed=0):
        obs = sc.world.obstacles
        assert 25 <= len(obs) <= 45
        kinds |= {type(o) for o in obs}
        assert all(1.0 <= o.r <= 3.5 for o in obs if isinstance(o, aahp.Circle))
        assert all(len(o.points) == 3 for o in obs if isinstance(o, aahp.Polygon))
    assert kinds == {aahp.Circle, aahp.Polygon}
    for sc in random_scenarios("corridors", 10, seed=0):
        walls = sc.world.obstacles
        rows = sorted({(round(w.y0, 9), round(w.y1, 9)) for w in walls})
        assert 2 <= len(rows) <= 4 and all(abs(y1 - y0 - 2) < 1e-9 for y0, y1 in rows)
        for y0, _ in rows:  # one gap of 6-12 m per wall
            xs = sorted((w.x0, w.x1) for w in walls if abs(w.y0 - y0) < 1e-9)
            span = [0.5, *[x for seg in xs for x in seg], 99.5]
            gaps = [b - a for a, b in zip(span[::2], span[1::2]) if b - a > 1e-9]
            assert len(gaps) == 1 and 6 <= gaps[0] <= 12


def test_unknown_kind_and_bad_counts_are_clear_errors():
    with pytest.raises(aahp.ScenarioError) as e:
        random_scenarios("mazes", 3, seed=0)
    for k in ("boxes", "clutter", "corridors", "movingai", "rosmaps"):
        assert k in str(e.value)
    with pytest.raises(aahp.InvalidValueError, match="n must be >= 0"):
        random_scenarios("boxes", -1)
    with pytest.raises(aahp.InvalidValueError, match="seed must be an integer"):
        random_scenarios("boxes", 1, seed=1.5)
    assert random_scenarios("boxes", 0) == []


def test_a_registered_kind_is_a_kind_everywhere():
    def ring(seed: int) -> aahp.Scenario:
        world = aahp.World(size=(30, 30), obstacles=[aahp.Circle(15, 15, 3 + seed % 3)])
        return aahp.Scenario(world=world, start=(3, 3, 0.78), goal=(27, 27), name=random_maps.scenario_name("ring", seed))

    register_kind("ring", ring)
    try:
        assert [s.name for s in random_scenarios("ring", 2, seed=4)] == ["ring-0004", "ring-0005"]
        assert parse_name("ring-0005") == ("ring", 5)
        with pytest.raises(aahp.ScenarioError, match="ring"):
            random_scenarios("nope", 1)
        with pytest.raises(ValueError, match="already registered"):
            register_kind("ring", ring)
    finally:
        del KINDS["ring"]
    assert parse_name("ring-0005") == ("ring-0005", None)
    with pytest.raises(ValueError, match="lower-case"):
        register_kind("Bad Name", ring)


def test_movingai_problems_at_robot_scale():
    scen = {}
    for sc in random_scenarios("movingai", 6, seed=0):
        assert 0.2 <= sc.robot_radius <= 0.3 and sc.world.grid is not None
        assert sc.step == 0.5 and sc.sensor_range == 3.5
        mapname = sc.description.split(" ")[0]
        if mapname not in scen:
            scen[mapname] = (DATA / "movingai" / f"{mapname}.scen").read_text().splitlines()[1:]
        # start and goal are the centres of one benchmark problem's cells
        sx, sy = (int(round(v / 0.5 - 0.5)) for v in sc.start[:2])
        gx, gy = (int(round(v / 0.5 - 0.5)) for v in sc.goal)
        assert any(line.split("\t")[4:8] == [str(sx), str(sy), str(gx), str(gy)] for line in scen[mapname])
        # heading along the first leg of the A* path
        p = sc.reference_path().path
        assert sc.start[2] == pytest.approx(math.atan2(p[1][1] - p[0][1], p[1][0] - p[0][0]))
    assert [s.name for s in random_scenarios("movingai", 2, seed=3)] == ["movingai-0003", "movingai-0004"]


def test_rosmaps_pairs_are_clear_reachable_and_deterministic():
    a = random_scenarios("rosmaps", 6, seed=0)
    b = random_scenarios("rosmaps", 6, seed=0)
    assert [(s.start, s.goal, s.robot_radius, s.description) for s in a] == [(s.start, s.goal, s.robot_radius, s.description) for s in b]
    for sc in random_scenarios("rosmaps", 20, seed=0):
        d = math.dist(sc.start[:2], sc.goal)
        # 5-40 m; the TurtleBot3 sandbox is a 5 m arena: there, 40% of its free area's diagonal
        assert (2.9 if sc.description.startswith("tb3_sandbox") else 5.0) <= d <= 40.0, sc.description
        assert sc.world.clearance(np.array([sc.start[:2], sc.goal])).min() > sc.robot_radius + 0.1
        sc.reference_path()
    # every map with cells of at most the 0.5 m step gets its share (TenByTen has 1 m cells)
    assert {s.description.split(":")[0] for s in random_scenarios("rosmaps", 20, seed=0)} == {"depot", "tb3_sandbox", "warehouse"}


def test_fixed_worlds_without_the_data_are_a_clear_error(tmp_path):
    with pytest.raises(aahp.ScenarioError, match="no \\*.map files in .*pass data_dir="):
        random_scenarios("movingai", 1, data_dir=tmp_path)
    with pytest.raises(aahp.ScenarioError, match="AAHP_DATA"):
        random_scenarios("rosmaps", 1, data_dir=tmp_path)


def test_docstring_examples():
    result = doctest.testmod(random_maps, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
