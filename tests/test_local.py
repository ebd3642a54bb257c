"""LocalPlanner: decisions from a LaserScan alone, identical to the simulator's scan sensing."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import aahp


def test_open_space_goes_straight_to_the_goal() -> None:
    lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
    nxt = lp.decide((0.0, 0.0, 0.0), np.full(181, np.inf), -math.pi / 2, math.pi / 180)
    assert nxt is not None and math.isclose(nxt[0], 0.5) and abs(nxt[1]) < 1e-12


def test_a_wall_seen_in_the_scan_is_avoided_and_a_dead_end_is_none() -> None:
    w = aahp.World(size=(10, 10), obstacles=[aahp.Rect(1.3, 0.5, 1.5, 9.5)])
    angles = -math.pi / 2 + np.arange(181) * math.pi / 180
    ranges = w.cast_rays((1.0, 5.0), angles, 3.5)
    lp = aahp.LocalPlanner(aahp.AHP(), robot_radius=0.2, step_length=0.5, goal=(9.0, 5.0), sensor_range=3.5)
    nxt = lp.decide((1.0, 5.0, 0.0), ranges, -math.pi / 2, math.pi / 180)
    assert nxt is not None
    # The move keeps the robot's disc clear of the wall the scan showed.
    assert w.segment_clearance((1.0, 5.0), nxt[:2]) > 0.2
    box = aahp.World(size=(10, 10), obstacles=[aahp.Rect(1.3, 0.5, 1.5, 9.5), aahp.Rect(0.5, 5.3, 1.5, 5.5),
                                                aahp.Rect(0.5, 4.5, 1.5, 4.7)])
    ranges = box.cast_rays((1.0, 5.0), angles, 3.5)
    assert lp.decide((1.0, 5.0, 0.0), ranges, -math.pi / 2, math.pi / 180) is None


def test_a_robot_the_scan_shows_inside_the_margin_of_a_wall_can_still_leave() -> None:
    # A wall 4 mm beyond the robot's radius, on its left, and a 2 cm scan margin: every move
    # starts inside the margin. The margin gives way to the clearance the robot has, so it drives
    # on along the wall or away from it, never closer.
    w = aahp.World(size=(20, 10), obstacles=[aahp.Rect(0, 5.204, 20, 6)])
    angles = -math.pi + np.arange(360) * (2 * math.pi / 360)
    ranges = w.cast_rays((5.0, 5.0), angles, 3.5)
    lp = aahp.LocalPlanner(aahp.AHP(), robot_radius=0.2, step_length=0.5, goal=(15.0, 5.0), sensor_range=3.5,
                           scan_margin=0.02)
    nxt = lp.decide((5.0, 5.0, 0.0), ranges, -math.pi, 2 * math.pi / 360)
    assert nxt is not None
    assert nxt[0] > 5.0  # on towards the goal
    assert w.segment_clearance((5.0, 5.0), nxt[:2]) >= 0.2 + 0.99 * 0.004 - 1e-9


def test_the_simulator_and_the_local_planner_decide_alike() -> None:
    """Scan sensing in simulation is LocalPlanner on the simulated scan (no movers to track)."""
    w = aahp.World(size=(20, 12), obstacles=[aahp.Rect(6, 3, 8, 9), aahp.Circle(13, 4, 1.2)])
    sc = aahp.Scenario.for_robot(w, (1.0, 6.0, 0.0), (19.0, 6.0), radius=0.25, lidar_range=3.5, sensing="scan",
                                 predict="none", recovery="none", lidar_fov=math.pi, lidar_rays=181)
    res = aahp.simulate(sc, aahp.AHP())
    assert res.steps > 5
    lp = aahp.LocalPlanner(aahp.AHP(), robot_radius=0.25, step_length=sc.step, goal=sc.goal, sensor_range=3.5,
                           n_rays=sc.n_rays)
    for k in range(min(res.steps - 1, 20)):
        pose = (*res.path[k], res.headings[k])
        ranges = w.scan(pose, math.pi, 181, 3.5)
        nxt = lp.decide(pose, ranges, -math.pi / 2, math.pi / 180, range_max=3.5)
        assert nxt is not None
        assert np.allclose(nxt[:2], res.path[k + 1], atol=1e-12), k


@pytest.mark.parametrize("bad", [dict(robot_radius=-1.0), dict(step_length=math.nan), dict(goal=(1.0,)),
                                 dict(path=np.zeros((0, 2))), dict(n_rays=0)])
def test_bad_arguments_raise_our_errors(bad: dict) -> None:
    kw = dict(robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
    kw.update(bad)
    with pytest.raises(aahp.AahpError):
        aahp.LocalPlanner(aahp.AAHP(), **kw)


def test_tracked_movers_are_avoided_in_space_and_time() -> None:
    lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
    free = np.full(181, np.inf)
    straight = lp.decide((0.0, 0.0, 0.0), free, -math.pi / 2, math.pi / 180)
    assert straight is not None and abs(straight[1]) < 1e-12
    # A person 1 m to the right of the straight move's end, walking left at 2 m/s, reaches it
    # during the step: the straight move is no longer chosen.
    lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
    nxt = lp.decide((0.0, 0.0, 0.0), free, -math.pi / 2, math.pi / 180,
                    movers=[[0.5, -1.0, 0.0, 2.0, 0.3]], dt=0.5)
    assert nxt is not None and abs(nxt[1]) > 0.05
    with pytest.raises(aahp.ShapeError):
        lp.decide((0.0, 0.0, 0.0), free, -math.pi / 2, math.pi / 180, movers=[[1.0, 2.0]])


def test_the_local_planner_is_a_view_of_a_navigator_and_decides_as_its_jump_tick() -> None:
    """Away from the goal, decide is the Navigator's own jump tick from the same scan."""
    w = aahp.World(size=(20, 12), obstacles=[aahp.Rect(6, 3, 8, 9), aahp.Circle(13, 4, 1.2)])
    lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.25, step_length=0.5, goal=(19.0, 6.0), sensor_range=3.5,
                           scan_margin=0.01)
    assert isinstance(lp.navigator, aahp.Navigator) and lp.navigator.scenario.sensing == "scan"
    assert not lp.navigator.tracks and not lp.navigator.remembers
    sc = aahp.Scenario(w, (1.0, 6.0, 0.0), (19.0, 6.0), robot_radius=0.25, sensor_range=3.5, step_length=0.5,
                       sensing="scan", predict="none", recovery="none", scan_margin=0.01)
    nav = aahp.Navigator(sc, aahp.AAHP(), path=[sc.goal])
    pose = sc.start
    for k in range(15):
        ranges = w.scan(pose, math.pi, 181, 3.5)
        mine = lp.decide(pose, ranges, -math.pi / 2, math.pi / 180, range_max=3.5, dt=0.5, dwell=2.0)
        cmd = nav.tick(0.5 * k, pose, scan=aahp.LaserScan(ranges, -math.pi / 2, math.pi / 180, 3.5))
        assert cmd.pose is not None and mine == cmd.pose, k
        pose = mine


def test_near_the_goal_it_steps_onto_the_goal_and_on_it_it_stays() -> None:
    lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(0.3, 0.0))
    free = np.full(181, np.inf)
    nxt = lp.decide((0.0, 0.0, 0.0), free, -math.pi / 2, math.pi / 180)
    assert nxt is not None and nxt[:2] == (0.3, 0.0)
    assert lp.decide((0.3, 0.0, 0.1), free, -math.pi / 2, math.pi / 180) == (0.3, 0.0, 0.1)
    # A tolerance below the distance: the planner's own step, not onto the goal.
    lp = aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(0.3, 0.0), goal_tolerance=0.1)
    nxt = lp.decide((0.0, 0.0, 0.0), free, -math.pi / 2, math.pi / 180)
    assert nxt is not None and math.isclose(math.hypot(*nxt[:2]), 0.5)
    with pytest.raises(aahp.AahpError):
        aahp.LocalPlanner(aahp.AAHP(), robot_radius=0.2, step_length=0.5, goal=(1.0, 0.0), goal_tolerance=-1.0)


def test_every_planner_that_decides_from_a_scan_is_served_and_orca_is_refused() -> None:
    free = np.full(181, np.inf)
    for planner in (aahp.AAHP(), aahp.AHP(), aahp.APF(), aahp.DWA(), aahp.PurePursuit()):
        lp = aahp.LocalPlanner(planner, robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
        nxt = lp.decide((0.0, 0.0, 0.0), free, -math.pi / 2, math.pi / 180)
        assert nxt is not None and 0.0 < nxt[0] <= 0.5 + 1e-9, type(planner).__name__
    with pytest.raises(aahp.UnknownMethodError):
        aahp.LocalPlanner(aahp.ORCA(), robot_radius=0.2, step_length=0.5, goal=(5.0, 0.0))
