"""Trust: every move is checked by the loop, "reached" means standing on the goal, every failed
episode says why, sizes are bounded, scenarios are immutable (issue 8)."""

from __future__ import annotations

import dataclasses
import math
import random

import numpy as np
import pytest

import aahp


def wall_scenario(**kw: object) -> aahp.Scenario:
    # The reproduction of issue 8: a thin wall between the robot and a goal within tolerance.
    w = aahp.World(size=(40, 40), obstacles=[aahp.Rect(11.9, 12, 12.1, 28)])
    return aahp.Scenario(w, (5, 20, 0), (13.2, 20), goal_tolerance=3, **kw)  # type: ignore[arg-type]


def independent_contacts(sc: aahp.Scenario, path: np.ndarray) -> int:
    """Moves of ``path`` whose swept disc touches the world, checked here from the geometry alone."""
    c = sc.world.segment_clearance(path[:-1], path[1:])
    return int(np.sum(np.atleast_1d(c) <= sc.robot_radius))


@pytest.mark.parametrize("planner", ["ahp", "aahp-no-astar", "aahp", "apf", "apf-astar"])
@pytest.mark.parametrize("feasibility", ["swept", "ray"])
def test_reached_means_standing_on_the_goal_even_behind_a_wall(planner: str, feasibility: str) -> None:
    sc = wall_scenario(feasibility=feasibility)
    res = aahp.simulate(sc, planner)
    if res.success:
        assert tuple(res.path[-1]) == sc.goal
        assert res.reason == ""
    else:
        assert res.reason, res.outcome
    assert independent_contacts(sc, res.path) == res.collisions


def test_the_wall_reproduction_no_longer_reports_reached_off_the_goal() -> None:
    sc = wall_scenario()
    for planner in ("ahp", "aahp-no-astar"):
        res = aahp.simulate(sc, planner)
        assert not (res.success and math.dist(res.path[-1], sc.goal) > 0)
        # Behind the wall the goal is 1.1 m away; the loop keeps planning instead of succeeding.
        assert res.outcome in ("loop", "max_steps", "stuck", "reached")


def random_boxes(seed: int) -> aahp.Scenario:
    rng = random.Random(seed)
    obs = []
    while len(obs) < 10:
        x, y = rng.uniform(8, 80), rng.uniform(8, 80)
        r = aahp.Rect(x, y, x + rng.uniform(3, 12), y + rng.uniform(3, 12))
        if math.dist((x, y), (5, 5)) > 8 and math.dist((x, y), (90, 90)) > 15:
            obs.append(r)
    w = aahp.World(size=(100, 100), obstacles=obs)
    return aahp.Scenario(w, (5, 5, math.pi / 4), (95, 95))


def test_every_move_is_checked_in_ray_mode_on_random_maps() -> None:
    """With the paper's ray feasibility, moves can graze corners: the loop finds each contact,
    and no episode that touched an obstacle ends "reached"."""
    episodes = contacts = 0
    for seed in range(12):
        base = random_boxes(seed)
        for feas in ("ray", "swept"):
            sc = dataclasses.replace(base, feasibility=feas)
            for planner in ("ahp", "aahp"):
                res = aahp.simulate(sc, planner)
                episodes += 1
                found = independent_contacts(sc, res.path)
                assert found == res.collisions
                if res.collisions:
                    contacts += 1
                    assert res.outcome == "collision" and "contact" in res.reason
                if feas == "swept" and planner != "apf":
                    assert res.collisions == 0  # swept feasibility never proposes a touching move
    assert episodes == 48


def test_stop_on_collision_false_counts_and_goes_on() -> None:
    w = aahp.World(size=(30.0, 30.0), obstacles=[aahp.Rect(12, 0.5, 13, 29.5)])
    sc = aahp.Scenario(world=w, start=(5.0, 15.0, 0.0), goal=(25.0, 15.0), stop_on_collision=False, max_steps=30)
    res = aahp.simulate(sc, aahp.APF(k_rep=0.0))
    assert res.collisions >= 1 and res.outcome != "collision"
    assert res.min_clearance == 0.0


def test_every_failed_episode_says_why() -> None:
    obstacles = [aahp.Rect(8.4, 8.4, 11.6, 8.6), aahp.Rect(8.4, 11.4, 11.6, 11.6),
                 aahp.Rect(8.4, 8.4, 8.6, 11.6), aahp.Rect(11.4, 8.4, 11.6, 11.6)]
    w = aahp.World(size=(30.0, 30.0), obstacles=obstacles)
    sc = aahp.Scenario(world=w, start=(10.0, 10.0, 0.0), goal=(25.0, 25.0), robot_radius=0.3)
    res = aahp.simulate(sc, "ahp")
    assert res.outcome == "stuck"
    assert res.reason == "no feasible candidate at (10.00, 10.00), heading 0.00"
    res = aahp.simulate(dataclasses.replace(sc, recovery="rotate"), "ahp")
    assert res.outcome == "stuck" and res.recoveries == sc.recovery_turns
    assert res.reason.endswith(f"after {sc.recovery_turns} in-place turns")
    res = aahp.simulate(aahp.scenario("four_obstacles"), "aahp", max_steps=5)
    assert res.outcome == "max_steps" and "step limit 5" in res.reason


def test_rotate_recovery_turns_a_robot_facing_a_wall_round() -> None:
    # Facing the dead end of a 1.2 m corridor with a forward field of view: no candidate is
    # feasible; the goal is behind the robot.
    walls = [aahp.Rect(0.5, 9.0, 6.5, 9.4), aahp.Rect(0.5, 10.6, 6.5, 11.0), aahp.Rect(6.5, 9.0, 7.0, 11.0)]
    w = aahp.World(size=(30.0, 20.0), obstacles=walls)
    sc = aahp.Scenario(w, (5.0, 10.0, 0.0), (1.5, 10.0), robot_radius=0.3, sensor_range=1.0)
    assert aahp.simulate(sc, "ahp").outcome == "stuck"
    res = aahp.simulate(dataclasses.replace(sc, recovery="rotate"), "ahp")
    assert res.success and res.recoveries >= 1
    assert tuple(res.path[-1]) == sc.goal


def test_scenarios_are_immutable_and_derived_ones_replan() -> None:
    sc = aahp.scenario("four_obstacles")
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.robot_radius = 0.5  # type: ignore[misc]
    a = sc.reference_path()
    sc2 = dataclasses.replace(sc, astar_resolution=1.0)
    assert sc2.reference_path().grid_length != a.grid_length


@pytest.mark.parametrize(
    "field,value",
    [("n_rays", 2**62), ("n_candidates", 2**62), ("n_rays", 10**9), ("n_candidates", 10**9),
     ("lidar_rays", 2**40), ("max_steps", 2**62), ("loop_visits", 2**70)],
)
def test_size_parameters_are_bounded_before_allocation(field: str, value: int) -> None:
    with pytest.raises(aahp.ScenarioError, match="limit"):
        dataclasses.replace(aahp.scenario("four_obstacles"), **{field: value})


def test_defaults_come_from_the_core() -> None:
    from aahp import _aahp

    d = _aahp.defaults()
    sc = aahp.scenario("four_obstacles")
    assert sc.robot_radius == d["sensor"]["robot_radius"] and sc.n_candidates == d["sensor"]["n_candidates"]
    assert aahp.Costs().rot_offset == d["costs"]["rot_offset"] and aahp.APF().k_rep == d["apf"]["k_rep"]
    # the paper's 1 m robot gets the core's A* grid; smaller robots a grid scaled to them
    assert sc.astar_grid == (d["astar"]["resolution"], d["astar"]["margin"])


def test_the_a_star_grid_scales_with_a_small_robot() -> None:
    # A 0.6 m door in a wall: a 0.2 m robot fits. The paper's grid (0.5 m cells inflated by
    # r + 0.25 m, then its fallbacks: no margin, 0.25 m cells) closes it; the default grid of a
    # 0.2 m robot (0.1 m cells, 0.05 m margin) keeps it.
    w = aahp.World(size=(12, 8), obstacles=[aahp.Rect(5.8, 0, 6.2, 3.7), aahp.Rect(5.8, 4.3, 6.2, 8)])
    sc = aahp.Scenario(w, (2, 4, 0), (10, 4), robot_radius=0.2, sensor_range=3.5, step_length=0.5)
    assert sc.astar_grid == (0.1, 0.05)
    path = np.asarray(sc.reference_path().path)
    assert np.interp(6.0, path[:, 0], path[:, 1]) == pytest.approx(4.0, abs=0.2)  # through the door
    assert aahp.simulate(sc, "aahp").outcome == "reached"
    paper_grid = dataclasses.replace(sc, astar_resolution=0.5, astar_margin=0.25)
    with pytest.raises(aahp.UnreachableError):
        paper_grid.reference_path()
    # derived once: replace keeps the grid in effect unless told to derive it again
    big = dataclasses.replace(sc, robot_radius=0.3)
    assert big.astar_grid == (0.1, 0.05)
    assert dataclasses.replace(sc, robot_radius=0.3, astar_resolution=None, astar_margin=None).astar_grid == (0.15, 0.075)
    # never finer than the map's own cells
    g = aahp.World.from_grid(np.zeros((40, 40), bool), resolution=0.25)
    assert aahp.Scenario(g, (1, 1, 0), (9, 9), robot_radius=0.2, step_length=0.5).astar_grid == (0.25, 0.05)


def test_a_step_too_small_for_the_map_is_refused() -> None:
    occ = np.zeros((20, 20), bool)
    w = aahp.World.from_grid(occ, resolution=0.5)
    with pytest.raises(aahp.ScenarioError, match="shorter than half a cell"):
        aahp.Scenario(w, (2.0, 2.0, 0.0), (8.0, 8.0), robot_radius=0.2, step_length=0.2, astar_resolution=0.25)
    with pytest.raises(aahp.ScenarioError, match="step_length"):
        aahp.Scenario(w, (2.0, 2.0, 0.0), (8.0, 8.0), robot_radius=0.3, step_length=-1.0)
    with pytest.raises(aahp.ScenarioError, match="step_length"):
        aahp.Scenario(w, (2.0, 2.0, 0.0), (8.0, 8.0), robot_radius=0.3, step_length=math.inf)
