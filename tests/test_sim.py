"""The simulation loop: outcomes, metrics, records, planner objects and errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import aahp


def open_scenario(**kw):
    world = aahp.World(size=(40.0, 40.0), obstacles=[aahp.Rect(15, 12, 25, 22)])
    return aahp.Scenario(world=world, start=(4.0, 4.0, 0.0), goal=(36.0, 36.0), **kw)


@pytest.mark.parametrize("planner", ["aahp", "aahp-no-astar", "ahp", "apf-astar"])
def test_planners_reach_an_easy_goal(planner):
    res = aahp.simulate(open_scenario(), planner)
    assert res.outcome == "reached" and res.success
    assert np.allclose(res.path[0], (4.0, 4.0))
    assert np.allclose(res.path[-1], (36.0, 36.0))


def test_metrics_are_computed_from_the_path():
    sc = open_scenario()
    res = aahp.simulate(sc, "aahp")
    seg = np.hypot(*np.diff(res.path, axis=0).T)
    assert res.distance == pytest.approx(seg.sum(), rel=1e-12)
    # Every move but the last (onto the goal) has length R.
    assert np.allclose(seg[:-1], sc.sensor_range)
    assert seg[-1] <= sc.tolerance + 1e-9
    d = np.diff(res.headings)
    wrapped = np.abs((d + np.pi) % (2 * np.pi) - np.pi)
    assert res.mean_heading_change == pytest.approx(wrapped.mean(), abs=1e-12)
    assert 0.0 < res.mean_safety <= 1.0
    assert res.steps == len(res.path) - 1 == len(res.headings) - 1


def test_path_stays_clear_of_obstacles():
    sc = open_scenario()
    for planner in ("aahp", "ahp", "aahp-no-astar"):
        res = aahp.simulate(sc, planner)
        assert sc.world.clearance(res.path).min() > sc.robot_radius


def test_loop_is_detected_not_run_to_max_steps():
    # Rotation-only weights drive straight and follow the border for ever; the goal in the middle
    # is never approached: the loop detector must end the episode long before max_steps.
    world = aahp.World(size=(20.0, 20.0), obstacles=[])
    sc = aahp.Scenario(world=world, start=(3.0, 3.0, 0.0), goal=(10.0, 10.0), max_steps=5000)
    res = aahp.simulate(sc, aahp.AHP(weights=(0.0, 1.0, 0.0)))
    assert res.outcome == "loop"
    assert res.steps < 1000


def test_stuck_when_no_candidate_is_feasible():
    # A pocket of walls 1.6 m around the start: every candidate at R = 2 m is inside a wall.
    obstacles = [aahp.Rect(8.4, 8.4, 11.6, 8.6), aahp.Rect(8.4, 11.4, 11.6, 11.6),
                 aahp.Rect(8.4, 8.4, 8.6, 11.6), aahp.Rect(11.4, 8.4, 11.6, 11.6)]
    world = aahp.World(size=(30.0, 30.0), obstacles=obstacles)
    sc = aahp.Scenario(world=world, start=(10.0, 10.0, 0.0), goal=(25.0, 25.0), robot_radius=0.3)
    res = aahp.simulate(sc, "ahp")
    assert res.outcome == "stuck" and res.steps == 0


def test_collision_outcome_for_apf_without_repulsion():
    world = aahp.World(size=(30.0, 30.0), obstacles=[aahp.Rect(12, 0.5, 13, 29.5)])
    sc = aahp.Scenario(world=world, start=(5.0, 15.0, 0.0), goal=(25.0, 15.0))
    res = aahp.simulate(sc, aahp.APF(k_rep=0.0))
    assert res.outcome == "collision"


def test_record_keeps_one_decision_per_step():
    sc = open_scenario()
    res = aahp.simulate(sc, "aahp", record=True)
    assert len(res.decisions) >= res.steps - 1
    d = res.decisions[3]
    g = sc.n_candidates
    assert d.candidates.shape == (g, 2) and d.objectives.shape == (g, 3) and d.feasible.shape == (g,)
    assert 0 <= d.choice < g and d.feasible[d.choice]
    assert len(d.local_winners) >= 1 and d.choice in set(d.local_winners.tolist())
    # The candidate the robot moved to is the recorded choice.
    assert np.allclose(res.path[4], d.candidates[d.choice])


def test_full_weight_set_runs():
    res = aahp.simulate(open_scenario(), aahp.AAHP(weight_set="full"))
    assert res.success


def test_unknown_planner_name():
    with pytest.raises(aahp.UnknownMethodError, match="unknown planner"):
        aahp.simulate(open_scenario(), "dijkstra")


def test_unreachable_goal_for_astar_methods():
    wall = aahp.Rect(19, 0, 21, 40)
    world = aahp.World(size=(40.0, 40.0), obstacles=[wall])
    sc = aahp.Scenario(world=world, start=(4.0, 4.0, 0.0), goal=(36.0, 36.0))
    with pytest.raises(aahp.UnreachableError, match="goal"):
        aahp.simulate(sc, "aahp")
    # Methods without A* still run and end with an outcome.
    assert aahp.simulate(sc, "ahp").outcome in aahp.OUTCOMES


def test_compare_runs_requested_rows_in_order():
    t = aahp.compare(open_scenario(), methods=["AAHP", "A* Path", "APF"])
    assert list(t) == ["AAHP", "A* Path", "APF"]
    assert math.isnan(t["A* Path"].mean_heading_change)
    assert t["A* Path"].distance >= math.dist((4, 4), (36, 36)) - 1e-9


def test_deterministic():
    a = aahp.simulate(open_scenario(), "aahp")
    b = aahp.simulate(open_scenario(), "aahp")
    assert np.array_equal(a.path, b.path)


@pytest.mark.parametrize(
    "planner, error",
    [
        (lambda: aahp.AHP(weights=(float("nan"), 0.2, 0.2)), aahp.InvalidValueError),
        (lambda: aahp.AHP(weights=(0.0, 0.0, 0.0)), aahp.InvalidValueError),
        (lambda: aahp.AHP(weights=(0.5, 0.5)), aahp.InvalidValueError),  # type: ignore[arg-type]
        (lambda: aahp.AHP(costs=aahp.Costs(dist_offset=-1.0)), aahp.InvalidValueError),
        (lambda: aahp.AAHP(weight_set=np.zeros((0, 3))), aahp.ShapeError),
        (lambda: aahp.AAHP(weight_set=np.ones((4, 2))), aahp.ShapeError),
        (lambda: aahp.AAHP(weight_set="half"), aahp.UnknownMethodError),
        (lambda: aahp.AAHP(global_distance="manhattan"), aahp.UnknownMethodError),
        (lambda: aahp.AAHP(global_weights=(-1.0, 1.0, 1.0)), aahp.InvalidValueError),
        (lambda: aahp.APF(n_rays=0), aahp.InvalidValueError),
        (lambda: aahp.APF(k_att=0.0), aahp.InvalidValueError),
        (lambda: aahp.APF(influence=float("inf")), aahp.InvalidValueError),
    ],
)
def test_bad_planner_parameters_raise_our_errors(planner, error):
    # Planner objects check their parameters when they are made (or, at the latest, when built).
    with pytest.raises(error):
        aahp.simulate(open_scenario(), planner())


def test_no_panic_escapes_from_the_planner_core():
    from aahp import _aahp

    sc = open_scenario()
    core = sc.world.core
    sensor = (1.0, 2.0, 2.0, math.pi, math.pi, 7, 5, 5, "swept", "area")
    bad_inputs = [
        lambda: _aahp.Planner.ahp(core, (36.0, 36.0), (1.0, -2.0, 2.0, math.pi, math.pi, 7, 5, 5, "swept", "area"), (1, 1, 1), (0.2, 1.0, 0.0, True)),
        lambda: _aahp.Planner.ahp(core, (36.0, 36.0), (1.0, 2.0, 2.0, 7.0, math.pi, 7, 5, 5, "swept", "area"), (1, 1, 1), (0.2, 1.0, 0.0, True)),
        lambda: _aahp.Planner.ahp(core, (float("nan"), 36.0), sensor, (1, 1, 1), (0.2, 1.0, 0.0, True)),
        lambda: _aahp.Planner.ahp(core, (36.0, 36.0), (1.0, 2.0, 2.0, math.pi, math.pi, 7, 5, 5, "teleport", "area"), (1, 1, 1), (0.2, 1.0, 0.0, True)),
        lambda: _aahp.Planner.aahp(core, (36.0, 36.0), sensor, np.ones((3, 3)), True, (0.2, 1.0, 0.0, True),
                                   (1, 1, 1), (0.2, 1.0, 0.0, True), "path", None),
        lambda: _aahp.Planner.aahp(core, (36.0, 36.0), sensor, np.ones((3, 3)), True, (0.2, 1.0, 0.0, True),
                                   (1, 1, 1), (0.2, 1.0, 0.0, True), "path", np.zeros((0, 2))),
        lambda: _aahp.Planner.apf(core, (36.0, 36.0), sensor, True, 1.0, 1.0, 1.0, 8, np.array([[1.0, 2.0, 3.0]])),
        lambda: _aahp.plan_reference_path(core, (-5.0, 4.0), (36.0, 36.0), 1.0, 0.5, 0.25, True),
        lambda: _aahp.plan_reference_path(core, (4.0, 4.0), (36.0, 36.0), 1.0, -0.5, 0.25, True),
        lambda: _aahp.plan_reference_path(core, (4.0, 4.0), (36.0, 36.0), 1.0, 0.5, float("nan"), True),
    ]
    for make in bad_inputs:
        with pytest.raises(aahp.AahpError):
            make()
    # Sizes beyond the core's bounds are refused before anything is allocated.
    for huge in [(1.0, 2.0, 2.0, math.pi, math.pi, 2**62, 5, 5, "swept", "area"),
                 (1.0, 2.0, 2.0, math.pi, math.pi, 7, 10**9, 5, "swept", "area"),
                 (1.0, 2.0, 2.0, math.pi, math.pi, 7, 5, 2**40, "swept", "area")]:
        with pytest.raises(aahp.TooLargeError):
            _aahp.Planner.ahp(core, (36.0, 36.0), huge, (1, 1, 1), (0.2, 1.0, 0.0, True))
    # A non-finite pose is an error; absurd finite poses return a status rather than panicking.
    p = _aahp.Planner.ahp(core, (36.0, 36.0), sensor, (1, 1, 1), (0.2, 1.0, 0.0, True))
    with pytest.raises(aahp.InvalidValueError):
        p.step(float("nan"), 1.0, 0.0)
    for pose in [(1e300, -1e300, 1e300), (-50.0, -50.0, 0.0), (20.0, 17.0, 0.0)]:
        status = p.step(*pose)[0]
        assert status in ("moved", "stuck")


def test_the_sensor_takes_ten_to_twelve_fields():
    from aahp import _aahp

    core = open_scenario().world.core
    head = (1.0, 2.0, 2.0, math.pi, math.pi, 7, 5, 5, "swept", "area")
    for sensor in (head, head + (True,), head + (True, 3.0), head + (False, 0.0)):
        _aahp.Planner.ahp(core, (36.0, 36.0), sensor, (1, 1, 1), (0.2, 1.0, 0.0, True))
    for bad in (head + (True, -1.0), head + (True, float("nan"))):
        with pytest.raises(aahp.InvalidValueError, match="lead_time"):
            _aahp.Planner.ahp(core, (36.0, 36.0), bad, (1, 1, 1), (0.2, 1.0, 0.0, True))
    for wrong in (head[:9], head + (True, 3.0, 1.0), head + ("yes",)):
        with pytest.raises(TypeError):
            _aahp.Planner.ahp(core, (36.0, 36.0), wrong, (1, 1, 1), (0.2, 1.0, 0.0, True))


def test_compare_keeps_planner_objects_with_the_same_name_apart():
    t = aahp.compare(open_scenario(), methods=[aahp.AHP(weights=(0.2, 0.2, 0.6)), aahp.AHP(weights=(0.6, 0.2, 0.2)), "ahp"])
    assert list(t) == ["AHP", "AHP (2)", "AHP with W_obj1"]
    assert np.array_equal(t["AHP"].path, t["AHP with W_obj1"].path)  # same weights, same episode
