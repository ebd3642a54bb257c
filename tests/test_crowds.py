"""People who react: the Mover contract for reactive policies, the crowd in the simulation, the
CrowdNav scenario kinds, ORCA as the robot's policy, and the crowd metrics recomputed by other
code."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import aahp
from aahp.crowd import CrowdStepper
from aahp.crowd_worlds import circle_crossing, square_crossing
from aahp.dynamic import movers_from_dicts

C = aahp.Circle


# ---- the Mover contract ---------------------------------------------------------------------


def test_route_is_the_default_policy_and_unchanged():
    m = aahp.Mover(C(0, 0, 0.3), waypoints=[(4, 0)], speed=1.0)
    assert m.policy == "route" and not m.reactive and m.goal is None
    assert m.center_at(1.0) == (1.0, 0.0)


def test_reactive_mover_fields():
    m = aahp.Mover(C(-4, 0, 0.3), goal=(4, 0), policy="orca", speed=1.2, sees_robot=True)
    assert m.reactive and m.goal == (4.0, 0.0) and m.speed == 1.2 and m.sees_robot
    assert m.center_at(5.0) == (-4.0, 0.0)  # outside a simulation it stands at its start
    assert aahp.Mover(C(0, 0, 0.3), goal=(1, 1), policy="social-force").speed == 1.0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"goal": None, "policy": "orca"}, "goal"),
        ({"goal": (1.0,), "policy": "orca"}, "goal"),
        ({"goal": (math.nan, 0.0), "policy": "orca"}, "finite"),
        ({"goal": "home", "policy": "orca"}, "goal"),
        ({"goal": (1, 0), "policy": "walk"}, "policy"),
        ({"goal": (1, 0), "policy": None}, "policy"),
        ({"goal": (1, 0), "policy": "orca", "speed": 0.0}, "speed"),
        ({"goal": (1, 0), "policy": "orca", "speed": -1.0}, "speed"),
        ({"goal": (1, 0), "policy": "orca", "speed": math.inf}, "speed"),
        ({"goal": (1, 0), "policy": "orca", "speed": "fast"}, "speed"),
        ({"goal": (1, 0), "policy": "orca", "offset": 2.0}, "offset"),
        ({"goal": (1, 0), "policy": "orca", "sees_robot": "yes"}, "sees_robot"),
        ({"goal": (1, 0), "waypoints": [(1, 0)]}, "goal"),  # a route mover has no goal
        ({"waypoints": [(1, 0)], "sees_robot": True}, "sees_robot"),
        ({}, "waypoint"),  # a route needs waypoints
    ],
)
def test_bad_mover_is_a_scenario_error(kwargs, match):
    with pytest.raises(aahp.ScenarioError, match=match):
        aahp.Mover(C(0, 0, 0.3), **kwargs)


def test_reactive_mover_is_a_disc():
    with pytest.raises(aahp.ScenarioError, match="disc"):
        aahp.Mover(aahp.Rect(0, 0, 1, 1), goal=(3, 3), policy="orca")


def test_reactive_mover_from_toml_dict():
    (m,) = movers_from_dicts([{"circle": [0, 0, 0.3], "goal": [3, 0], "policy": "orca", "sees_robot": True}])
    assert m.policy == "orca" and m.goal == (3.0, 0.0) and m.sees_robot and m.speed == 1.0


# ---- the crowd in time ------------------------------------------------------------------------


def _idle(sc: aahp.Scenario, seconds: float, at=(7.5, -7.5)) -> CrowdStepper:
    crowd = CrowdStepper(sc)
    crowd.advance(at, at, 0.0, seconds, sc.robot_radius)
    return crowd


@pytest.mark.parametrize("policy", ["orca", "social-force"])
def test_humans_reach_their_goals_in_an_empty_circle_crossing(policy):
    for seed in range(5):
        sc = circle_crossing(seed, policy=policy)
        crowd = _idle(sc, 25.0)
        for m, tr in zip(sc.movers, crowd.tracks):
            assert math.dist(tr.center_at(25.0), m.goal) < 0.1, (seed, m.name)


@pytest.mark.parametrize("n", [5, 10, 20])
def test_orca_humans_do_not_collide_with_each_other(n):
    worst = math.inf
    for seed in range(10):
        crowd = _idle(circle_crossing(seed, n_humans=n), 25.0)
        ts = np.linspace(0.0, 25.0, 1001)
        pos = np.stack([[tr.center_at(t) for t in ts] for tr in crowd.tracks])  # (n, T, 2)
        for i in range(n):
            for j in range(i + 1, n):
                gap = np.hypot(*(pos[i] - pos[j]).T) - 0.6
                worst = min(worst, float(gap.min()))
    # ORCA keeps them apart up to the steps where its linear program is infeasible and its
    # fallback minimises the violation, and dodgy_2d lets each agent take the whole margin when
    # outside the velocity obstacle (the paper: half): overlaps of a few cm (measured over seeds
    # 0-9, sampled every 25 ms: 4.2 cm with 5 humans, 17 cm with 10, 16 cm with 20; docs/crowds.md).
    assert worst > (-0.05 if n == 5 else -0.2), worst


def test_same_seed_same_episode():
    a = aahp.simulate(circle_crossing(4, n_humans=10, sees_robot=True), "aahp")
    b = aahp.simulate(circle_crossing(4, n_humans=10, sees_robot=True), "aahp")
    assert np.array_equal(a.path, b.path) and np.array_equal(a.times, b.times)
    assert all(np.array_equal(p, q) for p, q in zip(a.mover_paths, b.mover_paths))
    assert circle_crossing(4).movers == circle_crossing(4).movers != circle_crossing(5).movers


def test_scenario_kinds_are_registered():
    for kind in ("circle_crossing", "square_crossing"):
        scs = aahp.random_scenarios(kind, 2, 3, n_humans=10, sees_robot=True)
        assert [s.name for s in scs] == [f"{kind}-0003", f"{kind}-0004"]
        assert all(len(s.movers) == 10 and s.movers[0].sees_robot for s in scs)
    sq = square_crossing(0)
    assert all(abs(m.shape.cx) <= 5 and abs(m.goal[1]) <= 5 for m in sq.movers)
    with pytest.raises(aahp.InvalidValueError):
        circle_crossing(0, n_humans=-1)
    with pytest.raises(aahp.InvalidValueError):
        circle_crossing(0, policy="route")


def test_crowd_rooms_humans_walk_the_building():
    sc = aahp.random_scenarios("crowd_rooms", 1, 0)[0]
    assert len(sc.movers) == 5 and all(m.policy == "orca" for m in sc.movers)
    crowd = _idle(sc, 40.0, at=sc.start[:2])
    for tr in crowd.tracks:  # along their via points and never into a wall
        pts = np.asarray(tr.centers)
        assert (np.asarray(sc.world.clearance(pts)) > tr.radius - 0.05).all()


def test_humans_who_see_the_robot_give_way():
    # Pure pursuit drives straight through the crossing and never gives way (its target not
    # turned out of the humans' way: lead_time 0).
    blind = [aahp.simulate(circle_crossing(s, lead_time=0.0), "pure-pursuit") for s in range(10)]
    seeing = [aahp.simulate(circle_crossing(s, sees_robot=True, lead_time=0.0), "pure-pursuit") for s in range(10)]
    assert sum(r.outcome == "collision" for r in blind) >= 7
    assert sum(r.outcome == "collision" for r in seeing) <= sum(r.outcome == "collision" for r in blind) - 5
    assert np.mean([r.min_separation for r in seeing]) > np.mean([r.min_separation for r in blind])


def test_a_time_limit_is_a_timeout():
    sc = circle_crossing(0, time_limit=2.0)
    res = aahp.simulate(sc, "aahp")
    assert res.outcome == "max_steps" and res.timeout and "time limit" in res.reason
    assert res.time == pytest.approx(2.0)


# ---- ORCA as the robot's policy ---------------------------------------------------------------


def test_orca_robot_collides_with_humans_who_do_not_see_it():
    res = [aahp.simulate(circle_crossing(s), "orca") for s in range(20)]
    assert sum(r.outcome == "collision" for r in res) >= 6  # the benchmark's ORCA row collides often
    vis = [aahp.simulate(circle_crossing(s, sees_robot=True), "orca") for s in range(20)]
    assert sum(r.success for r in vis) >= 18


def test_orca_robot_takes_one_agent_per_human_whatever_the_prediction():
    # The crowd kinds predict with ORCA run forward (two discs a human for the planners); ORCA as
    # the robot's policy takes each human as it moves now: the kind's default and "auto" give
    # the same episode, and the policy is handed 5 agents for 5 humans.
    handed = []
    orca = aahp.ORCA()
    for s in range(3):
        sc = circle_crossing(s)
        assert sc.predict == "orca"
        a = aahp.simulate(sc, orca)
        b = aahp.simulate(dataclasses.replace(sc, predict="auto"), orca)
        assert a.outcome == b.outcome and np.array_equal(a.path, b.path)
    from aahp.nav import navigator as navmod

    step = navmod._PolicyNavigator.tick

    def spy(self, *args, **kw):
        if kw.get("movers") is not None:
            handed.append(len(kw["movers"]))
        return step(self, *args, **kw)

    navmod._PolicyNavigator.tick = spy
    try:
        aahp.simulate(circle_crossing(0), orca, max_steps=5)
    finally:
        navmod._PolicyNavigator.tick = step
    assert handed and set(handed) == {5}, handed


def test_orca_robot_needs_world_sensing():
    with pytest.raises(aahp.InvalidValueError, match="world"):
        aahp.simulate(circle_crossing(0, sensing="scan"), "orca")


# ---- the metrics, recomputed by other code -------------------------------------------------------


def _sampled_metrics(res: aahp.Result, radii, robot_radius: float, dt: float = 1e-3):
    """Discomfort and min_separation by dense sampling of the recorded motions (not the exact
    interval arithmetic of aahp.crowd.crowd_metrics)."""
    T = float(res.times[-1])
    ts = np.arange(0.0, T, dt) + 0.5 * dt
    rx, ry = np.interp(ts, res.times, res.path[:, 0]), np.interp(ts, res.times, res.path[:, 1])
    gaps = []
    for track, rm in zip(res.mover_paths, radii):
        mx, my = np.interp(ts, track[:, 0], track[:, 1]), np.interp(ts, track[:, 0], track[:, 2])
        gaps.append(np.hypot(mx - rx, my - ry) - robot_radius - rm)
    g = np.min(gaps, axis=0)
    return float(np.mean(g < 0.2)), float(g.min())


@pytest.mark.parametrize("seed, planner, visible", [(0, "aahp", False), (1, "dwa", True), (2, "orca", False), (3, "aahp", True)])
def test_discomfort_and_min_separation_recomputed_from_the_trajectories(seed, planner, visible):
    sc = circle_crossing(seed, n_humans=10, sees_robot=visible)
    res = aahp.simulate(sc, planner)
    assert len(res.times) == len(res.path) and np.all(np.diff(res.times) >= 0)
    assert res.times[-1] == pytest.approx(res.time)
    disc, sep = _sampled_metrics(res, [m.bounding_radius for m in sc.movers], sc.robot_radius)
    assert res.discomfort == pytest.approx(disc, abs=2e-3)
    assert res.min_separation == pytest.approx(sep, abs=2e-3)
    # The loop's own contact check agrees: a collision is a separation of 0 or less.
    assert (res.outcome == "collision") == (res.min_separation <= 1e-9)


def test_route_movers_get_crowd_metrics_too():
    sc = aahp.scenario("corridor_crossing")
    res = aahp.simulate(sc, "aahp")
    disc, sep = _sampled_metrics(res, [m.bounding_radius for m in sc.movers], sc.robot_radius, dt=5e-3)
    assert res.min_separation == pytest.approx(sep, abs=5e-3)
    assert res.discomfort == pytest.approx(disc, abs=5e-3)


def test_sweep_has_the_crowd_columns():
    df = aahp.sweep(aahp.random_scenarios("circle_crossing", 2, 0), planners=["orca"], progress=False, executor=None)
    for c in ("collision", "timeout", "time_to_goal", "discomfort", "min_separation"):
        assert c in df.columns
    ok = df[df["success"]]
    assert (ok["time_to_goal"] == ok["time"]).all()
    assert (df["collision"] == (df["outcome"] == "collision")).all()


def test_crowd_scenario_round_trips_through_toml():
    import tomllib

    from aahp.dynamic_worlds import scenario_to_toml
    from aahp.scenario import scenario_from_dict

    sc = circle_crossing(3, sees_robot=True)
    back = scenario_from_dict(tomllib.loads(scenario_to_toml(sc)))
    assert back.movers == sc.movers and back.time_limit == 25.0 and back.track_growth == sc.track_growth
    assert back.dwell_go_on is True


# ---- the ORCA rollout prediction (predict="orca", the crowd settings) ----------------------------


def test_the_crowd_kinds_predict_people_with_orca():
    assert circle_crossing(0).predict == square_crossing(0).predict == "orca"


#: Development seeds (circle crossing, invisible, 5 humans) in which the constant-velocity
#: prediction ran into a human (docs/crowds.md, "The ORCA rollout prediction").
_CV_COLLIDED = (51, 82, 113, 143, 172)


def test_the_crowd_settings_reach_the_goal_where_constant_velocity_collided():
    from aahp.crowd_worlds import crowd_planner

    for seed in _CV_COLLIDED:
        res = aahp.simulate(circle_crossing(seed), crowd_planner())
        assert res.outcome == "reached" and res.collisions == 0, (seed, res.reason)
        assert res.min_separation > 0
    # The same episodes with the constant-velocity prediction alone collide: what the test checks
    # is the prediction, not luck of the seeds.
    old = [aahp.simulate(circle_crossing(s, predict="auto", dwell_go_on=False, track_growth=0.2, lead_time=0.0),
                         crowd_planner()).outcome
           for s in _CV_COLLIDED]
    assert old.count("collision") >= 4, old


# ---- going on instead of standing for the dwell (dwell_go_on, the crowd settings) ---------------


def test_dwell_go_on_is_off_by_default_and_on_in_the_crowd_kinds():
    assert aahp.Scenario(aahp.World(size=(10, 10)), (3, 3, 0), (7, 7)).dwell_go_on is False
    assert circle_crossing(0).dwell_go_on and square_crossing(0).dwell_go_on
    assert circle_crossing(0, dwell_go_on=False).dwell_go_on is False
    with pytest.raises(aahp.ScenarioError, match="dwell_go_on"):
        dataclasses.replace(circle_crossing(0), dwell_go_on=1)


def test_going_on_does_not_flee_along_a_human_path():
    # Development seed 5: standing at each candidate for the dwell, the robot fled ahead of the
    # crowd walking its way (docs/crowds.md, "Going on"); able to go on, it crosses. (Both with
    # the target not turned, lead_time 0, as when this was measured.)
    from aahp.crowd_worlds import crowd_planner

    go = aahp.simulate(circle_crossing(5, lead_time=0.0), crowd_planner())
    stand = aahp.simulate(circle_crossing(5, dwell_go_on=False, lead_time=0.0), crowd_planner())
    assert go.outcome == "reached" and go.collisions == 0
    assert go.recoveries < stand.recoveries
    assert go.time < stand.time and go.distance < stand.distance


# ---- aiming past the crowd (lead_time, the crowd settings) ----------------------------------------


def test_lead_time_is_off_by_default_and_set_in_the_crowd_kinds():
    import tomllib

    from aahp.dynamic_worlds import scenario_to_toml
    from aahp.scenario import scenario_from_dict

    assert aahp.Scenario(aahp.World(size=(10, 10)), (3, 3, 0), (7, 7)).lead_time == 0.0
    assert circle_crossing(0).lead_time == square_crossing(0).lead_time == 3.0
    assert circle_crossing(0, sensing="scan").lead_time == 3.0
    assert scenario_from_dict(tomllib.loads(scenario_to_toml(circle_crossing(2)))).lead_time == 3.0
    for bad in (-1.0, float("nan"), float("inf"), "3", True):
        with pytest.raises(aahp.ScenarioError, match="lead_time"):
            dataclasses.replace(circle_crossing(0), lead_time=bad)


def test_aiming_past_the_crowd_is_quicker_and_keeps_farther_from_people():
    # Development seeds 0-19: with the target turned out of the humans' predicted way the robot
    # reaches the goal in every episode, sooner on average, and is near a human far less often
    # (docs/crowds.md, "Aiming past the crowd").
    from aahp.crowd_worlds import crowd_planner

    lead = [aahp.simulate(circle_crossing(s), crowd_planner()) for s in range(20)]
    off = [aahp.simulate(circle_crossing(s, lead_time=0.0), crowd_planner()) for s in range(20)]
    assert all(r.outcome == "reached" and r.collisions == 0 for r in lead)
    assert np.mean([r.time for r in lead]) < np.mean([r.time for r in off]) - 0.1
    assert np.mean([r.discomfort for r in lead]) < 0.5 * np.mean([r.discomfort for r in off])
    assert sum(a.time < b.time for a, b in zip(lead, off)) > sum(a.time > b.time for a, b in zip(lead, off))


def test_orca_prediction_discs():
    from aahp.crowd import Track, orca_prediction
    from aahp.tracking import exact_discs

    sc = circle_crossing(3)
    crowd = CrowdStepper(sc)
    # At the start nobody has been seen moving: every human stands, its discs do not grow.
    d0 = exact_discs(sc, 0.0, sc.step, crowd.movers)
    assert d0.shape == (10, 6) and (d0[:, 5] == 0).all()
    a, b = (0.0, -4.0), (0.0, -3.75)
    for k in range(8):
        crowd.advance(a, b, 0.25 * k, 0.25 * (k + 1), sc.robot_radius)
        a = b
    t = 2.0
    d = exact_discs(sc, t, sc.step, crowd.movers)
    cv = exact_discs(dataclasses.replace(sc, predict="auto"), t, sc.step, crowd.movers)
    assert d.shape == (10, 6)
    # Rolled out (first 5): centre and radius now, growth 0.3 plus the cone's spread; then each
    # human at its current velocity growing at track_growth (0.2), as predict="auto" has it.
    np.testing.assert_array_equal(d[:5, [0, 1, 4]], cv[:, [0, 1, 4]])
    assert (d[:5, 5] >= 0.3).all()
    np.testing.assert_array_equal(d[5:], cv)
    # Walking humans: the rolled-out velocity is about a walking speed.
    assert (np.hypot(d[:5, 2], d[:5, 3]) > 0.3).all()
    # The intent read from a track: the heading of its goal at its preferred speed (1 m/s).
    # The intent read from a track: the heading of its last step at about its fastest speed
    # seen (ORCA keeps the preferred velocity when it can), close to the true goal's heading;
    # its preferred speed the fastest seen (these humans give way from the start: under 1 m/s).
    for tr in crowd.movers:
        assert isinstance(tr, Track)
        h = tr.history(t)
        fastest = float(np.max(np.hypot(*np.diff(h[:, 1:], axis=0).T) / np.diff(h[:, 0])))
        gx, gy, speed, standing = tr.predictor(sc, sc.step).intent(h)
        assert not standing and speed == pytest.approx(fastest) and 0.5 < speed <= 1.0 + 1e-9
        c = tr.center_at(t)
        true_heading = math.atan2(tr.mover.goal[1] - c[1], tr.mover.goal[0] - c[0])
        assert abs(math.remainder(math.atan2(gy - c[1], gx - c[0]) - true_heading, math.tau)) < 0.45
    assert orca_prediction(sc, t, sc.step, [], np.zeros((0, 6))).shape == (0, 6)


def test_orca_prediction_leaves_route_movers_and_scan_sensing_alone():
    sc = aahp.scenario("corridor_crossing")
    a = aahp.simulate(sc, "aahp")
    b = aahp.simulate(dataclasses.replace(sc, predict="orca"), "aahp")
    np.testing.assert_array_equal(a.path, b.path)
    s1 = aahp.simulate(circle_crossing(5, sensing="scan"), "aahp")
    s2 = aahp.simulate(circle_crossing(5, sensing="scan", predict="auto"), "aahp")
    np.testing.assert_array_equal(s1.path, s2.path)
