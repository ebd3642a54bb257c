"""The ROS side that needs no ROS: the planner's parameters as a scenario, the map from an
occupancy grid, a global plan given to the Navigator, the command line's parameter file."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import aahp
from aahp.cli import main
from aahp.ros import find_scenario, params_yaml, planner_params, robot_scenario
from aahp.ros.convert import occupancy
from aahp.ros.params import PARAMS, defaults

#: The closed-loop test's world (tests/test_ros.py).
SCENARIO = Path(__file__).parent / "data" / "ros_wall.toml"


def test_the_planner_parameters_give_the_scenario_back() -> None:
    """The node's scenario from planner_params(sc), on the map the simulator publishes, runs as
    sc itself (same outcome and distance: the node and simulate share one Navigator)."""
    sc = find_scenario(str(SCENARIO))
    data, res, origin = occupancy(sc.world, 0.05)
    world = aahp.World.from_occupancy(data, res, (*origin, 0.0))
    rs = robot_scenario(planner_params(sc), world, sc.start, sc.goal, sc.lidar)
    same = {f.name for f in dataclasses.fields(sc)} - {"world", "name", "description", "paper", "goal_tolerance"}
    assert {k: getattr(rs, k) for k in same} == {k: getattr(sc, k) for k in same}
    assert rs.tolerance == sc.tolerance
    a, b = aahp.simulate(sc, "aahp"), aahp.simulate(rs, "aahp")
    assert (a.outcome, a.distance) == (b.outcome, pytest.approx(b.distance, rel=1e-9))


def test_every_parameter_has_a_description_and_a_valid_default() -> None:
    for p in PARAMS:
        assert p.description
        if p.range is not None:
            assert p.range[0] <= p.default <= p.range[1], p.name
        if p.choices:
            assert p.default in p.choices, p.name
    doc = yaml.safe_load(params_yaml(defaults()))
    assert set(doc["aahp_planner"]["ros__parameters"]) == {p.name for p in PARAMS}


def test_world_from_occupancy_follows_the_occupancy_grid_convention() -> None:
    occ = np.zeros((4, 6), np.int8)
    occ[0, 5] = 100  # row 0 is the bottom row: the cell at x in [2.5, 3), y in [0, 0.5)
    occ[3, 0] = -1
    w = aahp.World.from_occupancy(occ, 0.5, (0.0, 0.0, 0.0))
    assert w.bounds == (0.0, 0.0, 3.0, 2.0)
    assert w.clearance((2.75, 0.25)) == 0.0 and w.clearance((0.25, 1.75)) == 0.0
    assert aahp.World.from_occupancy(occ, 0.5, (0.0, 0.0, 0.0), unknown="free").clearance((0.25, 1.75)) > 0.0
    turned = aahp.World.from_occupancy(occ, 0.5, (0.0, 0.0, math.pi / 2))  # a quarter turn about the origin
    assert turned.bounds == (-2.0, 0.0, 0.0, 3.0)
    assert turned.clearance((-0.25, 2.75)) == 0.0


def test_the_navigator_follows_a_given_plan_instead_of_its_a_star_path() -> None:
    w = aahp.World(size=(10.0, 10.0))
    sc = aahp.Scenario.for_robot(w, (1.0, 1.0, 0.0), (9.0, 1.0), radius=0.2, lidar_range=3.5, kinematics="unicycle",
                                 sensing="scan")
    plan = np.array([[1.0, 1.0], [5.0, 6.0], [9.0, 1.0]])
    nav = aahp.Navigator(sc, "aahp", path=plan)
    assert np.array_equal(nav.current_reference, plan)
    nav.follow(plan[::2])
    assert np.array_equal(nav.current_reference, plan[::2])
    with pytest.raises(aahp.ShapeError):
        nav.follow([[1.0, math.nan]])
    with pytest.raises(aahp.ShapeError):
        aahp.Navigator(sc, "aahp", path=np.zeros((0, 2)))


def test_laser_scan_takes_a_full_turn_in_float32() -> None:
    """sensor_msgs/LaserScan's angles are float32: 360 rays over a full turn are 2 pi + 3e-7 rad."""
    inc = float(np.float32(2 * math.pi / 359))
    s = aahp.LaserScan(np.ones(360), float(np.float32(-math.pi)), inc, 3.5, angle_max=float(np.float32(math.pi)))
    assert s.fov == pytest.approx(2 * math.pi, abs=1e-6)
    with pytest.raises(aahp.InvalidValueError):
        aahp.LaserScan(np.ones(361), -math.pi, 2 * math.pi / 359, 3.5)


def test_ros_sim_writes_the_planner_parameters(tmp_path, capsys) -> None:
    out = tmp_path / "p.yaml"
    assert main(["ros", "sim", "--scenario", "factory_workers", "--write-params", str(out)]) == 0
    p = yaml.safe_load(out.read_text())["aahp_planner"]["ros__parameters"]
    assert (p["robot_radius"], p["sensor_range"], p["step_length"]) == (1.0, 2.0, 2.0)
    assert main(["ros", "sim", "--scenario", "no_such_world"]) == 2
    assert "not a shipped scenario" in capsys.readouterr().err
