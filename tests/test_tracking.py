"""What the robot knows of movers from its own scans, and how the planner predicts them.

Expected values are worked out by hand from the geometry of each case (a disc's centre and
velocity, a mirror image in a wall), never read back from the code under test.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import aahp
from aahp import _aahp
from aahp.dynamic_worlds import corridor_crossing
from aahp.tracking import ScanTracker, wall_images

FOV = 2 * math.pi
RAYS = 720


def _scene_scan(world: aahp.World, pose: tuple[float, float, float], shapes: list, r: float = 5.0) -> np.ndarray:
    seen = aahp.World(size=world.size, obstacles=list(world.obstacles) + shapes)
    return seen.scan(pose, FOV, RAYS, r)


def _scenario(world: aahp.World) -> aahp.Scenario:
    return aahp.Scenario(world, (2.0, 10.0, 0.0), (18.0, 10.0), robot_radius=0.25, sensor_range=5.0)


def _tracker(world: aahp.World, **params: float) -> ScanTracker:
    return ScanTracker(_scenario(world), fov=FOV, n_rays=RAYS, **params)


def test_a_walker_is_tracked_at_its_centre_radius_and_velocity() -> None:
    w = aahp.World(size=(20.0, 20.0))
    t = _tracker(w)
    pose = (2.0, 10.0, 0.0)
    for k in range(11):  # 1 s at 10 Hz: a 0.3 m walker 3 m ahead walking at (0.6, -0.8) m/s
        c = (5.0 + 0.06 * k, 11.0 - 0.08 * k)
        discs = t.update(pose, _scene_scan(w, pose, [aahp.Circle(*c, 0.3)]), FOV, 0.1 * k)
    assert discs.shape == (1, 6)
    cx, cy, vx, vy, rad, growth = discs[0]
    assert math.hypot(cx - 5.6, cy - 10.2) < 0.01
    assert math.hypot(vx - 0.6, vy + 0.8) < 0.05
    assert rad == pytest.approx(0.3 + t.pad, abs=0.01)
    assert growth == t.growth == ScanTracker.defaults()["growth"]
    # With growth=None, from the track's covariance: two velocity deviations.
    tc = ScanTracker(_scenario(w), None, fov=FOV, n_rays=RAYS)
    for k in range(11):
        c = (5.0 + 0.06 * k, 11.0 - 0.08 * k)
        discs = tc.update(pose, _scene_scan(w, pose, [aahp.Circle(*c, 0.3)]), FOV, 0.1 * k)
    sigma_v = tc.tracks()[0, 5]
    assert discs[0, 5] == pytest.approx(tc.growth_sigma * sigma_v)
    assert 0.1 < discs[0, 5] < 0.8


def test_two_walkers_passing_close_keep_their_own_tracks() -> None:
    # 0.7 m apart, walking in opposite directions: one-to-one association keeps two tracks with
    # opposite vertical velocities (nearest-track association would give both the same one).
    w = aahp.World(size=(20.0, 20.0))
    t = _tracker(w)
    pose = (2.0, 10.0, 0.0)
    for k in range(8):
        a = aahp.Circle(5.0, 9.0 + 0.1 * k, 0.25)
        b = aahp.Circle(5.7, 11.0 - 0.1 * k, 0.25)
        discs = t.update(pose, _scene_scan(w, pose, [a, b]), FOV, 0.1 * k)
    assert len(discs) == 2
    order = np.argsort(discs[:, 0])
    assert discs[order[0], 3] == pytest.approx(1.0, abs=0.1)
    assert discs[order[1], 3] == pytest.approx(-1.0, abs=0.1)


def test_a_box_the_map_does_not_know_stops_being_tracked_once_it_has_settled() -> None:
    w = aahp.World(size=(20.0, 20.0))
    t = _tracker(w)
    # Walker-sized, its face (0.36 m) shorter than ``flat_run``: a larger box, or a longer face,
    # is structure, never tracked.
    box = aahp.Rect(5.0, 9.82, 5.3, 10.18)
    counts, discs = [], []
    pose = (2.0, 10.0, 0.0)  # the robot waits in front of it
    for k in range(26):
        discs.append(len(t.update(pose, _scene_scan(w, pose, [box]), FOV, 0.1 * k)))
        counts.append(len(t.tracks()))
    assert counts[0] == discs[0] == 1  # first seen: a track, unknown (it might be moving): a disc
    assert discs[5] == 0  # seen standing for half a second: static, no disc
    # Hit in the same cells for `settle` s, its hits are static (not tracked); its static track
    # is kept `static_keep` s unseen (an obstacle does not go away), `coast` s with 0.
    assert counts[-1] == 1 and discs[-1] == 0
    t1 = _tracker(w, static_keep=0.0)
    for k in range(26):
        t1.update(pose, _scene_scan(w, pose, [box]), FOV, 0.1 * k)
    assert len(t1.tracks()) == 0
    # Settling is off with settle=0: the box stays a track, static (no disc).
    t0 = _tracker(w, settle=0.0)
    for k in range(26):
        discs_0 = t0.update(pose, _scene_scan(w, pose, [box]), FOV, 0.1 * k)
    tracks = t0.tracks()
    assert len(discs_0) == 0 and len(tracks) == 1 and tracks[0, 9] == 1.0


def test_a_walker_turning_round_is_re_learnt_within_half_a_second() -> None:
    w = aahp.World(size=(20.0, 20.0))
    t = _tracker(w)
    pose = (2.0, 10.0, 0.0)
    y = 9.0
    for k in range(30):  # up at 1 m/s for 2 s, then down
        v = 1.0 if k < 20 else -1.0
        y += 0.1 * v if k else 0.0
        discs = t.update(pose, _scene_scan(w, pose, [aahp.Circle(5.0, y, 0.3)]), FOV, 0.1 * k)
        if k == 19:
            assert discs[0, 3] == pytest.approx(1.0, abs=0.1)
    assert discs[0, 3] == pytest.approx(-1.0, abs=0.25)


def test_a_disc_heading_into_a_wall_gets_its_mirror_image() -> None:
    # A wall x <= 1 (the world's edge at x = 0 plus a mapped block): a 0.3 m disc at (3, 5)
    # walking left at 1 m/s touches it when its centre reaches x = 1.3, at t = 1.7 s; mirrored in
    # the line x = 1.3 the image starts at (-0.4, 5) walking right.
    w = aahp.World(size=(10.0, 10.0), obstacles=[aahp.Rect(0.0, 0.0, 1.0, 10.0)])
    d = np.array([[3.0, 5.0, -1.0, 0.0, 0.3, 0.1]])
    out = wall_images(w, d, horizon=2.5)
    assert out.shape == (2, 6)
    np.testing.assert_allclose(out[0], d[0])
    np.testing.assert_allclose(out[1], [-0.4, 5.0, 1.0, 0.0, 0.3, 0.1], atol=1e-6)
    # Too far to get there within the horizon, walking along the wall, or standing: no image.
    assert len(wall_images(w, d, horizon=1.5)) == 1
    assert len(wall_images(w, np.array([[3.0, 5.0, 0.0, 1.0, 0.3, 0.0]]), horizon=2.5)) == 1
    assert len(wall_images(w, np.array([[3.0, 5.0, 0.0, 0.0, 0.3, 0.0]]), horizon=2.5)) == 1


def test_a_growing_disc_blocks_a_move_the_fixed_disc_allows() -> None:
    # The core's check through the binding: a disc standing 1 m beyond the candidate straight
    # ahead. Fixed, the 0.5 m move and 2 s standing stay 0.5 m clear; growing at 0.3 m/s its
    # reach after 2.5 s is 0.25 + 0.25 + 0.75 > 1 m: the straight move is no longer chosen.
    w = aahp.World(size=(20.0, 20.0))
    sc = aahp.Scenario(w, (10.0, 10.0, 0.0), (18.0, 10.0), robot_radius=0.25, sensor_range=3.0, step_length=0.5)
    core = aahp.planners.planner_from_name("ahp").build(sc, None)
    fixed = np.array([[11.5, 10.0, 0.0, 0.0, 0.25]])
    grow = np.array([[11.5, 10.0, 0.0, 0.0, 0.25, 0.3]])
    _, x0, y0, *_ = core.step(10.0, 10.0, 0.0, None, fixed, (0.5, 2.0))
    _, x1, y1, *_ = core.step(10.0, 10.0, 0.0, None, grow, (0.5, 2.0))
    assert (x0, y0) == pytest.approx((10.5, 10.0))
    assert math.hypot(x1 - 10.5, y1 - 10.0) > 0.05
    with pytest.raises(_aahp.ShapeError):
        core.step(10.0, 10.0, 0.0, None, np.zeros((1, 7)), (0.5, 2.0))
    with pytest.raises(_aahp.AahpError):
        core.step(10.0, 10.0, 0.0, None, np.array([[11.5, 10.0, 0.0, 0.0, 0.25, -0.1]]), (0.5, 2.0))


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, True, "10"])
def test_bad_scan_rate_is_a_scenario_error(bad) -> None:
    with pytest.raises(_aahp.ScenarioError, match="scan_rate"):
        dataclasses.replace(corridor_crossing(0), scan_rate=bad)


@pytest.mark.parametrize("bad", [-0.1, math.nan, math.inf])
def test_bad_track_growth_is_a_scenario_error(bad) -> None:
    with pytest.raises(_aahp.ScenarioError, match="track_growth"):
        dataclasses.replace(corridor_crossing(0), track_growth=bad)


def test_dodging_walkers_in_view_is_waiting_not_a_loop() -> None:
    # Corridor seed 19: the robot waits among walkers for minutes (190 s to the goal). Counting
    # those entries, the paper's loop rule ends the episode; by default it gets through. (Seeds
    # 0, 6, 14 and 17 were this case until the tracker's classification changed: static clusters
    # not movers, standing young tracks not growing, slow walkers that have gone somewhere
    # moving, structure the map lacks not tracked: their robots no longer wait there.)
    sc = corridor_crossing(19, sensing="scan")
    waited = aahp.simulate(sc, "aahp")
    counted = aahp.simulate(dataclasses.replace(sc, traffic_loops=True), "aahp")
    assert waited.outcome == "reached"
    assert counted.outcome == "loop"


def test_held_out_corridors_meet_issue_10s_bar() -> None:
    """Issue 10's done-when on 20 corridors never used in development (seeds 7000-7019; 4-8
    walkers crossing, two unknown boxes): AAHP with scan sensing reaches at least 85% and
    collides in at most 5%. (The 400-world figures are in docs/dynamic.md.)"""
    res = [aahp.simulate(corridor_crossing(s, sensing="scan"), "aahp") for s in range(7000, 7020)]
    reached = sum(r.outcome == "reached" for r in res)
    collided = sum(r.collisions > 0 for r in res)
    assert reached >= 17, [r.reason for r in res if r.outcome != "reached"]
    assert collided <= 1


def test_recovery_auto_rotates_only_among_movers() -> None:
    w = aahp.World(size=(20.0, 20.0))
    walker = aahp.Mover(aahp.Circle(10.0, 5.0, 0.3), waypoints=[(10.0, 15.0)], speed=1.0)
    static = aahp.Scenario(w, (2.0, 10.0, 0.0), (18.0, 10.0), robot_radius=0.25, sensor_range=3.0)
    moving = dataclasses.replace(static, movers=(walker,))
    assert static.recovery == moving.recovery == "auto"
    assert static.recovery_mode == "none" and moving.recovery_mode == "rotate"
    assert dataclasses.replace(moving, recovery="none").recovery_mode == "none"
    # In corridors with crossing walkers "no feasible candidate" is a passing state: ending the
    # episode there (the paper's rule) stops robots that recovery gets through.
    worlds = [corridor_crossing(s, sensing="world") for s in range(5000, 5010)]
    none = [aahp.simulate(dataclasses.replace(sc, recovery="none"), "aahp") for sc in worlds]
    recovering = [aahp.simulate(sc, "aahp") for sc in worlds]  # for_robot: recovery="rotate"
    assert sum(r.outcome == "stuck" for r in none) >= 3
    assert sum(r.outcome == "reached" for r in recovering) > sum(r.outcome == "reached" for r in none)
    assert all(r.recoveries == 0 for r in none)


def test_bad_scans_are_errors_of_the_binding_not_crashes() -> None:
    w = aahp.World(size=(20.0, 20.0))
    t = _tracker(w)
    r = np.full(RAYS, 3.0)
    r[7] = np.nan
    with pytest.raises(_aahp.InvalidValueError, match="NaN"):
        t.observe((2.0, 10.0, 0.0), r, FOV, 0.0)
    with pytest.raises(_aahp.ShapeError):
        t.observe((2.0, 10.0, 0.0), np.full(RAYS - 1, 3.0), FOV, 0.0)
    with pytest.raises(_aahp.UnknownMethodError, match="speed"):
        _tracker(w, speed=1.0)
    with pytest.raises(_aahp.InvalidValueError, match="noise"):
        _tracker(w, noise=-1.0)
    sc = aahp.Scenario.for_robot(w, (2.0, 10.0, 0.0), (18.0, 10.0), radius=0.25, lidar_range=5.0,
                                 sensing="scan", replan="blocked")
    from aahp.replan import Replanner

    rp = Replanner(sc)
    with pytest.raises(_aahp.ShapeError):
        rp.observe((2.0, 10.0, 0.0), np.full(10, 3.0), sc.lidar[0], 0.0)
    with pytest.raises(_aahp.InvalidValueError):
        rp.blocked(np.array([[0.0, 0.0], [np.nan, 1.0]]), (0.0, 0.0), np.ones((1, 4)))


def test_the_replan_world_marks_the_remembered_cells_in_a_grid_map() -> None:
    # A grid map (0.05 m cells) and the memory's 0.1 m cells: each remembered cell marks the grid
    # cell of its centre, found with Python's floor division (`//`), as the front did.
    occ = np.zeros((80, 120), dtype=bool)
    occ[:, 0] = True
    w = aahp.World.from_grid(occ, resolution=0.05, origin=(-1.0, -0.5))
    sc = aahp.Scenario(w, (0.0, 1.5, 0.0), (4.5, 1.5), robot_radius=0.2, sensor_range=3.0, step_length=0.3,
                       sensing="scan", replan="blocked")
    from aahp.replan import Replanner, grid_arg

    rp = Replanner(sc)
    truth = aahp.World(size=(6.0, 4.0), origin=(-1.0, -0.5), obstacles=[aahp.Rect(1.5, 1.0, 1.9, 2.0)])
    pose = (0.0, 1.5, 0.0)
    ranges = truth.scan(pose, sc.lidar[0], sc.lidar[1], sc.sensor_range)
    rp.observe(pose, ranges, sc.lidar[0], 0.0)
    cells = rp.cells
    assert cells
    world = rp._core.world_with_cells(grid_arg(w))
    res, (ox, oy) = rp.res, rp.origin
    for i, j in cells:
        cx, cy = ox + (i + 0.5) * res, oy + (j + 0.5) * res
        col, row = int((cx + 1.0) // 0.05), int((cy + 0.5) // 0.05)
        centre = (-1.0 + (col + 0.5) * 0.05, -0.5 + (row + 0.5) * 0.05)
        assert float(world.clearance(np.array([centre]))[0]) == 0.0
    # A map of shapes gets the cells as squares.
    sc2 = dataclasses.replace(sc, world=aahp.World(size=(6.0, 4.0), origin=(-1.0, -0.5)))
    rp2 = Replanner(sc2)
    rp2.observe(pose, ranges, sc.lidar[0], 0.0)
    assert len(rp2._world().obstacles) == len(rp2.cells)


#: ``benches/python/unknown_boxes.py`` seed 3 (boxes the map lacks, rounded to the millimetre):
#: stuck at (5.50, 5.26) when the tracker's young tracks of box corners closed every candidate.
_UNKNOWN_BOXES_3 = ((3.07, 5.159, 4.01, 6.02), (3.115, 5.077, 4.708, 5.489), (6.414, 8.619, 8.109, 9.22),
                    (4.237, 2.509, 5.304, 3.263), (8.288, 4.883, 8.797, 7.811), (6.854, 4.531, 7.695, 6.104),
                    (3.837, 6.43, 4.383, 7.193))


def test_a_robot_that_tracks_from_its_scans_recovers_even_where_the_simulator_has_no_movers() -> None:
    # Whether the world holds movers is not the robot's to know when it tracks them from its
    # scans: "auto" recovers there (docs/dynamic.md, "Recovery where the robot cannot know").
    sc = aahp.Scenario(aahp.World(size=(12, 12)), start=(1.5, 1.5, math.pi / 4), goal=(10.5, 10.5), robot_radius=0.3,
                       sensor_range=3.5, step_length=0.5, sensing="scan", replan="blocked",
                       unknown=tuple(aahp.Rect(*r) for r in _UNKNOWN_BOXES_3))
    assert not sc.movers and sc.recovery_mode == "rotate"
    assert dataclasses.replace(sc, predict="none").recovery_mode == "none"  # no tracker: the paper's
    assert dataclasses.replace(sc, sensing="world").recovery_mode == "none"  # the world known exactly
    res = aahp.simulate(sc, "aahp")
    assert res.outcome == "reached" and res.collisions == 0 and res.recoveries >= 1
    # Without the recovery the same episode ends stuck, where its young tracks closed every candidate.
    stuck = aahp.simulate(dataclasses.replace(sc, recovery="none"), "aahp")
    assert stuck.outcome == "stuck" and "no feasible candidate" in stuck.reason
