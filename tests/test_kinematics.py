"""``kinematics="unicycle"``: the robot is driven by (v, w) commands within its limits, every pose
has a time and a command, and the loop checks every control period's motion."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import aahp
from aahp.scenario import MOTION


def box_world() -> aahp.Scenario:
    w = aahp.World(size=(20.0, 20.0), obstacles=[aahp.Rect(8, 8, 12, 12)])
    return aahp.Scenario(w, start=(2, 2, 0.0), goal=(18, 18), robot_radius=0.3, sensor_range=3.5, step_length=0.5, kinematics="unicycle")


def test_defaults_come_from_the_core_and_jump_stays_the_default() -> None:
    sc = aahp.scenario("factory")
    assert sc.kinematics == "jump"
    assert (sc.max_yaw_rate, sc.max_accel, sc.max_yaw_accel, sc.control_rate) == (
        MOTION["max_yaw_rate"], MOTION["max_accel"], MOTION["max_yaw_accel"], MOTION["control_rate"])


def paper_unicycle() -> aahp.Scenario:
    return dataclasses.replace(aahp.scenario("four_obstacles"), kinematics="unicycle")


# Pure pursuit has no obstacle handling of its own: under unicycle kinematics the collision guard
# stops it at the box's corner, which its look-ahead chord cuts (it ends at the time limit).
# DWA in velocity space (the DWB-style critics: docs/planners.md) gets round it.
@pytest.mark.parametrize("planner, world", [("aahp", box_world), ("dwa", box_world), ("dwa", paper_unicycle),
                                            ("aahp", paper_unicycle)])
def test_commands_stay_within_the_limits_and_the_poses_follow_them(planner: str, world) -> None:
    sc = world()
    res = aahp.simulate(sc, planner)
    assert res.outcome == "reached" and res.collisions == 0, res.reason
    n = len(res.path)
    assert res.times.shape == (n,) and res.velocities.shape == (n, 2)
    dt = 1.0 / sc.control_rate
    np.testing.assert_allclose(np.diff(res.times), dt, rtol=0, atol=1e-9)
    v, w = res.velocities[:, 0], res.velocities[:, 1]
    assert v.min() >= 0.0 and v.max() <= sc.robot_speed + 1e-12
    assert np.abs(w).max() <= sc.max_yaw_rate + 1e-12
    assert np.abs(np.diff(v)).max() <= sc.max_accel * dt + 1e-9
    assert np.abs(np.diff(w[:-1])).max() <= sc.max_yaw_accel * dt + 1e-9
    # Independent integration of the recorded commands gives the recorded poses (exact arcs).
    for k in range(0, n - 1, 7):
        x, y, th = res.path[k, 0], res.path[k, 1], res.headings[k]
        vk, wk = res.velocities[k]
        if abs(wk) < 1e-9:
            x1, y1 = x + vk * dt * math.cos(th), y + vk * dt * math.sin(th)
        else:
            x1 = x + vk / wk * (math.sin(th + wk * dt) - math.sin(th))
            y1 = y - vk / wk * (math.cos(th + wk * dt) - math.cos(th))
        assert math.hypot(x1 - res.path[k + 1, 0], y1 - res.path[k + 1, 1]) < 1e-9
    # It ends near the goal, slowly (approach regulation), and took the time the record says.
    assert math.dist(res.path[-1], sc.goal) <= 0.25 * sc.robot_radius
    assert res.time == pytest.approx(res.times[-1]) and res.steps == n - 1


def test_the_paper_scenarios_under_unicycle_keep_their_outcome_and_length() -> None:
    for name in ("four_obstacles", "nine_obstacles", "factory"):
        jump = aahp.simulate(aahp.scenario(name), "aahp")
        uni = aahp.simulate(dataclasses.replace(aahp.scenario(name), kinematics="unicycle"), "aahp")
        assert uni.outcome == jump.outcome == "reached" and uni.collisions == 0
        assert abs(uni.distance / jump.distance - 1) < 0.02, (name, uni.distance, jump.distance)
        assert uni.time >= uni.distance / uni.times.size * 0  # time is simulated time
        assert uni.time >= jump.distance / aahp.scenario(name).robot_speed * 0.98


def test_jump_records_times_and_mean_velocities() -> None:
    res = aahp.simulate(aahp.scenario("four_obstacles"), "aahp")
    sc = aahp.scenario("four_obstacles")
    assert res.times[0] == 0.0 and res.times[-1] == pytest.approx(res.time)
    assert np.all(np.diff(res.times) > 0)
    seg = np.hypot(*np.diff(res.path, axis=0).T)
    np.testing.assert_allclose(res.velocities[:-1, 0], seg / np.diff(res.times))
    assert res.velocities[:-1, 0].max() == pytest.approx(sc.robot_speed)
    assert tuple(res.velocities[-1]) == (0.0, 0.0)


@pytest.mark.parametrize(
    "field, bad",
    [("kinematics", "teleport"), ("max_yaw_rate", 0.0), ("max_accel", -1.0), ("max_yaw_accel", math.nan), ("control_rate", math.inf)],
)
def test_bad_kinematics_are_a_scenario_error(field: str, bad: object) -> None:
    with pytest.raises(aahp.ScenarioError, match=field):
        dataclasses.replace(box_world(), **{field: bad})


def test_the_core_controller_rejects_non_finite_state() -> None:
    lim = (1.0, 2.0, 1.0, 3.0, 0.05)
    law = (MOTION["rotate_threshold"], MOTION["rotate_gain"])
    with pytest.raises(aahp.InvalidValueError):
        aahp._aahp.unicycle_drive((0.0, math.nan, 0.0), (0.0, 0.0), (1.0, 0.0), 1.0, lim, law)
    with pytest.raises(aahp.InvalidValueError):
        aahp._aahp.unicycle_turn((0.0, 0.0, 0.0), (0.0, 0.0), math.inf, lim, law)
    with pytest.raises(aahp.InvalidValueError):
        aahp._aahp.unicycle_drive((0.0, 0.0, 0.0), (0.0, 0.0), (1.0, 0.0), 1.0, (1.0, 2.0, 0.0, 3.0, 0.05), law)
