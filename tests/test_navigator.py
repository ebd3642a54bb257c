"""``aahp.Navigator``: the robot side of an episode, one tick at a time, the same in simulation and
on a robot; ``aahp.LaserScan``; bad input to ``tick``."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import aahp


def scenario(kinematics: str = "unicycle") -> aahp.Scenario:
    w = aahp.World(size=(10.0, 10.0), obstacles=[aahp.Rect(4.0, 0.0, 4.5, 6.0)])
    return aahp.Scenario(w, start=(1.0, 1.0, 0.0), goal=(8.0, 1.0), robot_radius=0.3, sensor_range=3.5,
                         step_length=0.5, sensing="scan", kinematics=kinematics)


def full_scan(sc: aahp.Scenario, pose: tuple[float, float, float]) -> aahp.LaserScan:
    fov, n = sc.lidar
    ranges = sc.world.scan(pose, fov, n, sc.sensor_range)
    return aahp.LaserScan(ranges, angle_min=-0.5 * fov, angle_increment=fov / (n - 1), range_max=sc.sensor_range)


def drive(sc: aahp.Scenario, nav: aahp.Navigator, ticks: int) -> tuple[list[aahp.Command], tuple[float, float, float]]:
    """A host of our own: scans every other tick, integrates the commands exactly."""
    pose, vel, out, t = sc.start, (0.0, 0.0), [], 0.0
    dt = 1.0 / sc.control_rate
    for k in range(ticks):
        cmd = nav.tick(t, pose, vel, full_scan(sc, pose) if k % 2 == 0 else None)
        out.append(cmd)
        if cmd.status in ("reached", "stuck"):
            break
        t += dt
        vel = (cmd.v, cmd.w)
        pose = aahp._aahp.unicycle_integrate(pose, vel, dt)
        assert float(sc.world.clearance(pose[:2])) > sc.robot_radius
    return out, pose


def test_a_host_of_its_own_drives_the_navigator_round_the_wall_to_the_goal() -> None:
    sc = scenario()
    cmds, pose = drive(sc, aahp.Navigator(sc, "aahp"), 2000)
    assert cmds[-1].status == "reached", cmds[-1]
    assert math.dist(pose[:2], sc.goal) <= 0.25 * sc.robot_radius
    assert all(c.status in aahp.navigator.STATUSES for c in cmds)
    assert all(0.0 <= c.v <= sc.robot_speed and abs(c.w) <= sc.max_yaw_rate for c in cmds)
    assert any(c.decided for c in cmds) and not all(c.decided for c in cmds)
    assert (cmds[-1].v, cmds[-1].w) == (0.0, 0.0)


def test_simulate_is_a_host_of_the_same_navigator() -> None:
    # simulate's unicycle episode and a plain host loop over Navigator.tick agree pose for pose
    # (simulate also scans every other tick at 10 Hz scans and 20 Hz control).
    sc = dataclasses.replace(scenario(), predict="none")
    res = aahp.simulate(sc, "aahp")
    nav = aahp.Navigator(sc, "aahp")
    cmds, pose = drive(sc, nav, len(res.path) + 5)
    assert res.outcome == "reached"
    assert len(cmds) == len(res.path)  # one command per pose; the last says reached
    np.testing.assert_allclose(pose[:2], res.path[-1], atol=1e-9)


def test_simulate_and_a_host_of_its_own_agree_with_tracking_and_re_planning_on() -> None:
    # Perception and memory run inside the core navigator: simulate (the centred fan it scans)
    # and a host that gives LaserScans take the same path through it, re-plans included.
    w = aahp.World(size=(12.0, 8.0))
    sc = aahp.Scenario(w, start=(1.0, 4.0, 0.0), goal=(11.0, 4.0), robot_radius=0.3, sensor_range=3.5,
                       step_length=0.5, sensing="scan", kinematics="unicycle", replan="blocked",
                       unknown=[aahp.Rect(5.0, 2.5, 5.3, 5.5)])
    res = aahp.simulate(sc, "aahp")
    assert res.outcome == "reached" and res.replans >= 1 and res.collisions == 0
    # The scene simulate scans (the map plus the unknown wall): a world holding the wall as a
    # mapped obstacle gives ranges that differ in the last bits (up to 4e-14 m), enough to flip a
    # young track somewhere along 18 s of episode.
    truth = aahp.sim._scene(sc)
    nav = aahp.Navigator(sc, "aahp")
    assert nav.tracks and nav.remembers
    pose, vel, t = sc.start, (0.0, 0.0), 0.0
    fov, n = sc.lidar
    dt = 1.0 / sc.control_rate
    poses = [pose]
    for k in range(len(res.path) + 5):
        scan = None
        if k % 2 == 0:
            scan = aahp.LaserScan(truth.scan(pose, fov, n, sc.sensor_range), -0.5 * fov, fov / (n - 1), sc.sensor_range)
        cmd = nav.tick(t, pose, vel, scan)
        if cmd.status in ("reached", "stuck"):
            break
        t += dt
        vel = (cmd.v, cmd.w)
        pose = aahp._aahp.unicycle_integrate(pose, vel, dt)
        poses.append(pose)
    assert cmd.status == "reached" and nav.replans == res.replans
    np.testing.assert_allclose(np.asarray(poses)[:, :2], res.path, atol=1e-6)
    np.testing.assert_array_equal(nav.current_reference, res.reference_path)


def test_the_tracker_takes_parameters_by_name() -> None:
    sc = scenario()
    aahp.Navigator(sc, "aahp", tracker={"noise": 0.03, "min_hits": 4})
    with pytest.raises(aahp.UnknownMethodError, match="unknown tracker parameter"):
        aahp.Navigator(sc, "aahp", tracker={"no_such_parameter": 1.0})
    with pytest.raises(aahp.InvalidValueError):
        aahp.Navigator(sc, "aahp", tracker={"noise": float("nan")})
    with pytest.raises(aahp.InvalidValueError, match="expected a number"):
        aahp.Navigator(sc, "aahp", tracker={"noise": "small"})  # type: ignore[dict-item]


def test_perceived_gives_the_discs_of_the_walker_in_view() -> None:
    # A walker crossing 1.5 m ahead of a robot standing in an empty map, scanned at 10 Hz: after
    # a few scans the perceived discs hold one at the walker, moving its way; no tracker, none.
    sc = dataclasses.replace(scenario(), world=aahp.World(size=(10.0, 10.0)), predict="auto")
    nav = aahp.Navigator(sc, "aahp")
    assert nav.tracks and nav.perceived.shape == (0, 6)
    fov, n = sc.lidar
    pose = (2.0, 5.0, 0.0)
    for k in range(8):
        t = 0.1 * k
        truth = aahp.World(size=(10.0, 10.0), obstacles=[aahp.Circle(3.5, 3.5 + 0.8 * t, 0.25)])
        nav.tick(t, pose, (0.0, 0.0), aahp.LaserScan(truth.scan(pose, fov, n, 3.5), -0.5 * fov, fov / (n - 1), 3.5))
    d = nav.perceived
    near = d[np.hypot(d[:, 0] - 3.5, d[:, 1] - (3.5 + 0.8 * 0.7)) < 0.2]
    assert len(near) == 1, d
    assert near[0, 3] == pytest.approx(0.8, abs=0.2) and abs(near[0, 2]) < 0.2
    off = aahp.Navigator(dataclasses.replace(sc, predict="none"), "aahp")
    off.tick(0.0, pose, (0.0, 0.0), aahp.LaserScan(truth.scan(pose, fov, n, 3.5), -0.5 * fov, fov / (n - 1), 3.5))
    assert not off.tracks and off.perceived.shape == (0, 6)


def test_jump_kinematics_give_the_pose_and_need_a_scan_every_tick() -> None:
    sc = scenario("jump")
    nav = aahp.Navigator(sc, "aahp")
    cmd = nav.tick(0.0, sc.start, scan=full_scan(sc, sc.start))
    assert cmd.status == "driving" and cmd.pose is not None and cmd.decided
    assert math.dist(cmd.pose[:2], sc.start[:2]) == pytest.approx(sc.step)
    assert cmd.v == pytest.approx(sc.robot_speed)
    with pytest.raises(aahp.InvalidValueError, match="jump kinematics"):
        nav.tick(0.5, cmd.pose)


def test_a_map_less_navigator_decides_from_the_scan_alone() -> None:
    # An empty world: the navigator knows only what the scan shows (a wall the map lacks).
    sc = dataclasses.replace(scenario(), world=aahp.World(size=(10.0, 10.0)))
    truth = aahp.World(size=(10.0, 10.0), obstacles=[aahp.Rect(2.0, 0.0, 2.2, 3.0)])
    nav = aahp.Navigator(sc, "aahp")
    pose, vel, dt = sc.start, (0.0, 0.0), 1.0 / sc.control_rate
    for k in range(3000):
        fov, n = sc.lidar
        scan = aahp.LaserScan(truth.scan(pose, fov, n, 3.5), -0.5 * fov, fov / (n - 1), 3.5) if k % 2 == 0 else None
        cmd = nav.tick(k * dt, pose, vel, scan)
        if cmd.status == "reached":
            break
        vel = (cmd.v, cmd.w)
        pose = aahp._aahp.unicycle_integrate(pose, vel, dt)
        assert float(truth.clearance(pose[:2])) > sc.robot_radius, pose
    assert cmd.status == "reached"


def test_laser_scan_follows_the_ros_conventions() -> None:
    s = aahp.LaserScan([1.0, np.nan, -1.0, np.inf, 9.0, 0.05], angle_min=-0.25, angle_increment=0.1,
                       range_max=3.5, range_min=0.1)
    # NaN, negative, below range_min and beyond range_max are all "no return".
    assert list(s.ranges) == [1.0, np.inf, np.inf, np.inf, np.inf, np.inf]
    assert s.fov == pytest.approx(0.5)
    aahp.LaserScan(np.ones(6), -0.25, 0.1, 3.5, angle_max=0.25)
    with pytest.raises(aahp.InvalidValueError, match="length disagrees"):
        aahp.LaserScan(np.ones(7), -0.25, 0.1, 3.5, angle_max=0.25)
    for bad in (dict(ranges=[]), dict(ranges=np.ones((2, 2))), dict(angle_min=math.nan),
                dict(angle_increment=math.inf), dict(range_max=0.0), dict(range_max=-1.0),
                dict(angle_increment=0.0), dict(angle_increment=1.0), dict(ranges=["a"] * 6)):
        kw = dict(ranges=np.ones(10), angle_min=-0.25, angle_increment=0.1, range_max=3.5) | bad
        with pytest.raises(aahp.InvalidValueError):
            aahp.LaserScan(**kw)


def test_bad_input_to_tick_is_a_clear_error_or_the_safe_command() -> None:
    sc = scenario()
    nav = aahp.Navigator(sc, "aahp")
    scan = full_scan(sc, sc.start)
    for pose in ((math.nan, 1.0, 0.0), (1.0, math.inf, 0.0), (1.0, 1.0), "pose"):
        with pytest.raises(aahp.InvalidValueError, match="pose"):
            nav.tick(0.0, pose, scan=scan)
    with pytest.raises(aahp.InvalidValueError, match="velocity"):
        nav.tick(0.0, sc.start, (math.nan, 0.0), scan)
    with pytest.raises(aahp.InvalidValueError, match="time"):
        nav.tick(math.nan, sc.start, scan=scan)
    with pytest.raises(aahp.InvalidValueError, match="LaserScan"):
        nav.tick(0.0, sc.start, scan=np.ones(360))  # type: ignore[arg-type]
    nav.tick(1.0, sc.start, scan=scan)
    with pytest.raises(aahp.InvalidValueError, match="backwards"):
        nav.tick(0.5, sc.start, scan=scan)
    # A pose jump: the safe command (zero velocity), then a new decision from the new pose.
    cmd = nav.tick(1.05, (1.0, 4.0, 0.0), (0.0, 0.0), full_scan(sc, (1.0, 4.0, 0.0)))
    assert (cmd.v, cmd.w, cmd.local_goal) == (0.0, 0.0, None) and "pose jumped" in cmd.reason
    # All "no return": nothing in sight; the navigator drives on (open space).
    blind = aahp.LaserScan(np.full(360, np.nan), -math.pi, math.pi / 180, 3.5)
    cmd = nav.tick(1.10, (1.0, 4.0, 0.0), (0.0, 0.0), blind)
    assert cmd.status == "driving" and math.isfinite(cmd.v)


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(
    ranges=st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.just(0.0)), min_size=1, max_size=400),
    angle_min=st.floats(-4.0, 1.0),
    x=st.floats(0.5, 9.5),
    y=st.floats(0.5, 9.5),
    th=st.floats(-10.0, 10.0),
)
def test_any_scan_gives_a_finite_bounded_command_or_a_clear_error(ranges, angle_min, x, y, th) -> None:
    sc = scenario()
    nav = aahp.Navigator(sc, "aahp")
    n = len(ranges)
    inc = min(0.0175, 2 * math.pi / max(n, 1))
    scan = aahp.LaserScan(np.array(ranges), angle_min=angle_min, angle_increment=inc, range_max=3.5)
    try:
        cmd = nav.tick(0.0, (x, y, th), (0.0, 0.0), scan)
    except aahp.AahpError as e:
        assert str(e)
        return
    assert cmd.status in aahp.navigator.STATUSES
    assert math.isfinite(cmd.v) and math.isfinite(cmd.w)
    assert 0.0 <= cmd.v <= sc.robot_speed and abs(cmd.w) <= sc.max_yaw_rate
