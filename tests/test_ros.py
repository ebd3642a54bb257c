"""The ROS 2 nodes over DDS: the closed loop (aahp_sim and aahp_planner as two processes) against
simulate() of the same scenario, and bad input over the wire.

DDS stays on the machine: every process gets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST,
FASTDDS_BUILTIN_TRANSPORTS=SHM and a ROS_DOMAIN_ID of its own test; every node a test starts is
ended by the test (its process group), in a finally.

Skipped only when rclpy cannot be imported (.ci/run installs aahp[ros] first, so CI runs it).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

import aahp  # noqa: E402
from aahp.ros import find_scenario, params_yaml, planner_params  # noqa: E402

DATA = Path(__file__).parent / "data"
SCENARIO = DATA / "ros_wall.toml"
#: Domain ids of this file: 40 + the test's position (distinct from any other test file's).
DOMAIN_BASE = 40


def _env(domain: int) -> dict[str, str]:
    env = dict(os.environ)
    env.update(ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", FASTDDS_BUILTIN_TRANSPORTS="SHM", ROS_DOMAIN_ID=str(domain))
    return env


class Nodes:
    """Processes started by one test, each in its own process group, and a client node in the
    test process on the same domain."""

    def __init__(self, domain: int, tmp: Path) -> None:
        self.domain, self.tmp = domain, tmp
        self.procs: list[subprocess.Popen[bytes]] = []
        self.saved = {k: os.environ.get(k) for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTDDS_BUILTIN_TRANSPORTS", "ROS_DOMAIN_ID")}
        os.environ.update({k: _env(domain)[k] for k in self.saved})  # this process's participant too
        self.ctx = rclpy.Context()
        from rclpy.signals import SignalHandlerOptions

        rclpy.init(context=self.ctx, domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node

        self.node = Node("aahp_test_client", context=self.ctx)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)

    def start(self, *args: str) -> subprocess.Popen[bytes]:
        log = open(self.tmp / f"{args[1]}-{len(self.procs)}.log", "wb")
        p = subprocess.Popen([sys.executable, "-m", "aahp", "ros", *args], env=_env(self.domain), stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    def spin(self, seconds: float, until: Any = None) -> bool:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.02)
            if until is not None and until():
                return True
        return until is None

    def close(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v

    def logs(self) -> str:
        return "\n".join(f.read_text(errors="replace")[-3000:] for f in sorted(self.tmp.glob("*.log")))


@pytest.fixture
def nodes(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Nodes]:
    names = [i.name for i in request.session.items if i.fspath == request.node.fspath]
    domain = DOMAIN_BASE + names.index(request.node.name)
    n = Nodes(domain, tmp_path)
    try:
        yield n
    finally:
        n.close()


def _goal(x: float, y: float, frame: str = "map") -> Any:
    from geometry_msgs.msg import PoseStamped

    g = PoseStamped()
    g.header.frame_id = frame
    g.pose.position.x, g.pose.position.y = x, y
    g.pose.orientation.w = 1.0
    return g


class Client:
    """Subscriptions to what the planner publishes, publishers of what it reads."""

    def __init__(self, n: Nodes) -> None:
        from geometry_msgs.msg import PoseStamped, Twist
        from nav_msgs.msg import Odometry
        from rclpy.qos import qos_profile_sensor_data
        from std_msgs.msg import String

        self.n = n
        self.status: list[dict[str, Any]] = []
        self.cmds: list[tuple[float, float]] = []
        self.odom: list[tuple[float, float]] = []
        self.contacts: list[str] = []
        nd = n.node
        self.status_sub = nd.create_subscription(String, "/aahp/status", lambda m: self.status.append(json.loads(m.data)), 100)
        nd.create_subscription(String, "/aahp/contacts", lambda m: self.contacts.append(m.data), 100)
        self.cmd_sub = nd.create_subscription(Twist, "/cmd_vel", lambda m: self.cmds.append((m.linear.x, m.angular.z)), 100)
        nd.create_subscription(Odometry, "/odom", lambda m: self.odom.append((m.pose.pose.position.x, m.pose.pose.position.y)),
                               qos_profile_sensor_data)
        self.goal_pub = nd.create_publisher(PoseStamped, "/goal_pose", 10)

    def wait_for_planner(self) -> None:
        def matched() -> bool:
            return (self.goal_pub.get_subscription_count() > 0 and self.cmd_sub.get_publisher_count() > 0
                    and self.status_sub.get_publisher_count() > 0)

        assert self.n.spin(30.0, matched), self.n.logs()

    def last(self) -> dict[str, Any]:
        return self.status[-1] if self.status else {}


def test_closed_loop_reaches_the_goal_as_simulate_does(nodes: Nodes, tmp_path: Path) -> None:
    """aahp_sim (lockstep) and aahp_planner (on sim time) reach the goal of the scenario; the end
    point, the path length and the contacts agree with simulate() of the same scenario.

    Tolerance: 20% on the path length. The Navigator's decisions depend sharply on their inputs:
    simulate's own loop run with the time as k * period instead of a running sum, or with 0.1 mm
    of noise on the scan's hits, travels 12.8 to 15.1 m against simulate's 15.2 m in this world
    (5 variants, up to -16%); over ROS the scans are float32 and the first tick comes when the goal
    does, not at t = 0. The end point: within the goal checker's tolerance of the goal in both."""
    sc = find_scenario(str(SCENARIO))
    ref = aahp.simulate(sc, "aahp")
    assert ref.outcome == "reached" and ref.collisions == 0
    params = tmp_path / "planner.yaml"
    params.write_text(params_yaml(planner_params(sc)), encoding="utf-8")
    c = Client(nodes)
    nodes.start("sim", "--scenario", str(SCENARIO), "--lockstep", "--lockstep-timeout", "0.2")
    nodes.start("planner", "--params", str(params), "--ros-args", "-p", "use_sim_time:=true")
    c.wait_for_planner()
    assert nodes.spin(30.0, lambda: len(c.odom) > 0), nodes.logs()
    k0 = len(c.odom)
    c.goal_pub.publish(_goal(*sc.goal))
    done = nodes.spin(120.0, lambda: c.last().get("status") in ("reached", "stuck", "rejected"))
    assert done and c.last()["status"] == "reached", (c.last(), nodes.logs())
    nodes.spin(0.5)
    path = np.array(c.odom[k0:])
    length = float(np.hypot(*np.diff(path, axis=0).T).sum())
    end = path[-1]
    assert math.dist(end, sc.goal) <= 0.25 * sc.robot_radius + 1e-3
    assert math.dist(ref.path[-1], sc.goal) <= 0.25 * sc.robot_radius + 1e-3
    assert abs(length - ref.distance) <= 0.20 * ref.distance, (length, ref.distance)
    assert c.contacts == []
    assert c.cmds[-1] == (0.0, 0.0)


class Fake:
    """A planner alone, fed by this test: odometry, scans, a map and goals."""

    def __init__(self, nodes: Nodes, tmp: Path, **params: Any) -> None:
        from nav_msgs.msg import OccupancyGrid, Odometry
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import LaserScan

        self.n, self.c = nodes, Client(nodes)
        p = {"robot_radius": 0.2, "sensor_range": 3.5, **params}
        f = tmp / "fake.yaml"
        f.write_text(params_yaml(p), encoding="utf-8")
        nd = nodes.node
        self.odom_pub = nd.create_publisher(Odometry, "/odom", 10)
        self.scan_pub = nd.create_publisher(LaserScan, "/scan", 10)
        self.clock_pub = nd.create_publisher(Clock, "/clock", 10)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.map_pub = nd.create_publisher(OccupancyGrid, "/map", latched)
        self.publish_map()
        nodes.start("planner", "--params", str(f))
        self.c.wait_for_planner()

    def publish_map(self) -> None:
        from nav_msgs.msg import OccupancyGrid

        occ = np.zeros((100, 100), np.int8)
        occ[40:60, 60:80] = 100  # a block at x, y in [3, 4) x [2, 3)
        m = OccupancyGrid()
        m.header.frame_id = "map"
        m.info.resolution, m.info.width, m.info.height = 0.05, 100, 100
        m.info.origin.orientation.w = 1.0
        m.data = occ.ravel().tolist()
        self.map_pub.publish(m)

    def feed(self, seconds: float, scan: Any = None, until: Any = None) -> bool:
        """Odometry (at (1, 1), standing) and ``scan`` (default: a good one) at 20 Hz."""
        from nav_msgs.msg import Odometry

        end = time.monotonic() + seconds
        while time.monotonic() < end:
            od = Odometry()
            od.header.frame_id = "map"
            od.pose.pose.position.x = od.pose.pose.position.y = 1.0
            od.pose.pose.orientation.w = 1.0
            self.odom_pub.publish(od)
            self.scan_pub.publish(self.scan() if scan is None else scan)
            if self.n.spin(0.05, until) and until is not None:
                return True
        return until is None

    @staticmethod
    def scan(n: int = 360, ranges: Any = None, angle_max: float | None = None) -> Any:
        from sensor_msgs.msg import LaserScan

        s = LaserScan()
        s.header.frame_id = "base_link"
        s.angle_min, s.angle_increment = -math.pi, 2 * math.pi / max(n - 1, 1)
        s.angle_max = s.angle_min + (n - 1) * s.angle_increment if angle_max is None else angle_max
        s.range_min, s.range_max = 0.1, 3.5
        s.ranges = [float("inf")] * n if ranges is None else [float(r) for r in ranges]
        return s

    def statuses(self) -> list[str]:
        return [s["status"] for s in self.c.status]


def test_bad_scans_stop_the_robot_with_a_reason(nodes: Nodes, tmp_path: Path) -> None:
    """NaN, inf, below range_min and above range_max are "no return" (the robot drives on);
    a length that disagrees with the angles, or an empty scan, stops it with the reason; a good
    scan afterwards lets it drive again. The node never dies."""
    f = Fake(nodes, tmp_path)
    f.c.goal_pub.publish(_goal(4.5, 4.5))
    odd = Fake.scan(ranges=[float("nan"), float("inf"), 0.01, 99.0] * 90)
    assert f.feed(5.0, odd, lambda: f.c.last().get("status") == "driving"), (f.c.status[-3:], nodes.logs())
    f.feed(0.3, odd)
    assert any(v != 0 or w != 0 for v, w in f.c.cmds[-5:])
    for bad, words in ((Fake.scan(ranges=[1.0] * 200, angle_max=math.pi), "disagrees"), (Fake.scan(n=0, ranges=[]), "non-empty")):
        n0 = len(f.c.status)
        assert f.feed(5.0, bad, lambda: any(s["status"] == "stopped" and words in s["reason"] for s in f.c.status[n0:]))
        f.feed(0.3, bad)
        assert f.c.cmds[-1] == (0.0, 0.0)
        assert f.feed(5.0, None, lambda: f.c.last().get("status") == "driving"), nodes.logs()
    assert all(p.poll() is None for p in nodes.procs), nodes.logs()


def test_stale_scan_stops_the_robot(nodes: Nodes, tmp_path: Path) -> None:
    f = Fake(nodes, tmp_path, scan_timeout=0.3)
    f.c.goal_pub.publish(_goal(4.5, 4.5))
    assert f.feed(5.0, None, lambda: f.c.last().get("status") == "driving"), nodes.logs()
    from nav_msgs.msg import Odometry

    end = time.monotonic() + 3.0  # odometry only
    while time.monotonic() < end and "old" not in f.c.last().get("reason", ""):
        od = Odometry()
        od.header.frame_id = "map"
        od.pose.pose.position.x = od.pose.pose.position.y = 1.0
        od.pose.pose.orientation.w = 1.0
        f.odom_pub.publish(od)
        nodes.spin(0.05)
    assert f.c.last()["status"] == "stopped" and "scan is" in f.c.last()["reason"], f.c.last()
    nodes.spin(0.3)
    assert f.c.cmds[-1] == (0.0, 0.0)


@pytest.mark.parametrize("goal, frame, words", [((3.5, 2.5), "map", "collision"), ((4.5, 4.5), "odom", "frame"),
                                                ((math.nan, 1.0), "map", "not finite")])
def test_bad_goals_are_rejected_with_a_reason(nodes: Nodes, tmp_path: Path, goal: Any, frame: str, words: str) -> None:
    f = Fake(nodes, tmp_path)
    f.c.goal_pub.publish(_goal(*goal, frame=frame))
    assert f.feed(5.0, None, lambda: f.c.last().get("status") == "rejected"), (f.c.status[-3:], nodes.logs())
    assert words in f.c.last()["reason"], f.c.last()
    nodes.spin(0.3)  # the zero command travels on another topic than the status
    assert f.c.cmds and f.c.cmds[-1] == (0.0, 0.0)
    f.c.goal_pub.publish(_goal(4.5, 4.5))  # a good goal afterwards is taken
    assert f.feed(5.0, None, lambda: f.c.last().get("status") == "driving"), nodes.logs()


def test_shutdown_publishes_zero_velocity(nodes: Nodes, tmp_path: Path) -> None:
    f = Fake(nodes, tmp_path)
    f.c.goal_pub.publish(_goal(4.5, 4.5))
    assert f.feed(5.0, None, lambda: any(v != 0 or w != 0 for v, w in f.c.cmds)), nodes.logs()
    n0 = len(f.c.cmds)
    p = nodes.procs[0]
    os.killpg(p.pid, signal.SIGTERM)
    p.wait(timeout=10)
    nodes.spin(0.5)
    assert len(f.c.cmds) > n0 and f.c.cmds[-1] == (0.0, 0.0)
    assert p.returncode == 0, nodes.logs()


def test_a_plan_on_the_plan_topic_is_followed(nodes: Nodes, tmp_path: Path) -> None:
    """A nav_msgs/Path on /plan (Nav2's planner server) is a goal and the reference path:
    /local_plan shows the robot, its local goal and the plan's points ahead."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path as PathMsg

    f = Fake(nodes, tmp_path)
    local: list[list[tuple[float, float]]] = []
    nodes.node.create_subscription(PathMsg, "/local_plan",
                                   lambda m: local.append([(p.pose.position.x, p.pose.position.y) for p in m.poses]), 10)
    pub = nodes.node.create_publisher(PathMsg, "/plan", 10)
    assert nodes.spin(10.0, lambda: pub.get_subscription_count() > 0)
    plan = PathMsg()
    plan.header.frame_id = "map"
    for x, y in ((1.0, 1.0), (1.5, 4.0), (4.5, 4.5)):
        ps = PoseStamped()
        ps.header.frame_id = "map"
        ps.pose.position.x, ps.pose.position.y = x, y
        ps.pose.orientation.w = 1.0
        plan.poses.append(ps)
    pub.publish(plan)
    assert f.feed(5.0, None, lambda: f.c.last().get("status") == "driving" and bool(local)), (f.c.status[-3:], nodes.logs())
    assert f.c.last()["goal"] == [4.5, 4.5]
    assert local[-1][0] == pytest.approx((1.0, 1.0)) and local[-1][-2:] == [(1.5, 4.0), (4.5, 4.5)]


def test_a_clock_that_goes_back_plans_again(nodes: Nodes, tmp_path: Path) -> None:
    """On sim time, a clock that jumps back (a restarted simulation) rebuilds the Navigator: the
    node drives on, it does not raise (the Navigator refuses time going backwards)."""
    from rosgraph_msgs.msg import Clock

    f = Fake(nodes, tmp_path, use_sim_time=True)

    def run(t0: float, seconds: float, until: Any) -> bool:
        end, t = time.monotonic() + seconds, t0
        while time.monotonic() < end:
            f.clock_pub.publish(Clock(clock=rclpy.time.Time(seconds=t).to_msg()))
            if f.feed(0.05, None, until):
                return True
            t += 0.05
        return False

    f.c.goal_pub.publish(_goal(4.5, 4.5))
    assert run(100.0, 5.0, lambda: f.c.last().get("status") == "driving" and f.c.last()["t"] > 99), nodes.logs()
    assert run(1.0, 5.0, lambda: f.c.last().get("status") == "driving" and f.c.last()["t"] < 50), (f.c.status[-3:], nodes.logs())
    assert "clock went back" in nodes.logs()
    assert all(p.poll() is None for p in nodes.procs)
