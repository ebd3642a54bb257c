"""The ``aahp_sim`` node: the simulated world of a scenario over ROS 2.

Each control period (``1 / control_rate`` of simulated time) it integrates the latest
``/cmd_vel`` with the unicycle model (the command clamped to the scenario's speed, yaw rate and
accelerations), checks the move against the world as :func:`aahp.simulate` does (the robot's
swept disc against the map, the unknown obstacles and the movers), and publishes ``/odom`` (in
the map frame), ``/clock``, and at ``scan_rate`` a ``/scan`` of the simulated world (movers and
unknown obstacles included). ``/map`` (transient local) is the scenario's map (not the unknown
obstacles nor the movers); contacts go to ``/aahp/contacts`` (a JSON string).

Pacing: ``rate`` times real time, or ``lockstep``: the next period starts as soon as a command
came for this one (or after ``lockstep_timeout`` s of wall time), so a planner on sim time sees
exactly one tick per period, as in :func:`aahp.simulate`, as fast as both can go.
"""

from __future__ import annotations

import json
import math
import time
from typing import Any

import numpy as np
import rclpy  # type: ignore[import-untyped]
from geometry_msgs.msg import Twist, TwistStamped  # type: ignore[import-untyped]
from nav_msgs.msg import OccupancyGrid, Odometry  # type: ignore[import-untyped]
from rclpy.node import Node  # type: ignore[import-untyped]
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # type: ignore[import-untyped]
from rosgraph_msgs.msg import Clock  # type: ignore[import-untyped]
from sensor_msgs.msg import LaserScan  # type: ignore[import-untyped]
from std_msgs.msg import String  # type: ignore[import-untyped]

from aahp import _aahp
from aahp.ros.convert import occupancy, quaternion_of
from aahp.worlds.scenario import Scenario
from aahp.sim import _Truth

CONTACTS_TOPIC = "/aahp/contacts"


def _time_msg(ns: int) -> Any:
    from builtin_interfaces.msg import Time  # type: ignore[import-untyped]

    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


class SimNode(Node):  # type: ignore[misc]
    """``aahp_sim``: see the module docs."""

    def __init__(self, sc: Scenario, *, frame: str = "map", map_resolution: float = 0.05, **kwargs: Any) -> None:
        super().__init__("aahp_sim", **kwargs)
        self.sc, self.frame = sc, frame
        # The simulated world as simulate has it: reactive movers stepped with the robot's moves.
        self.truth = _Truth(sc)
        self.scene, self.sensor = self.truth.scene, self.truth.sensor
        self.fov, self.rays = sc.lidar
        self.inc = self.fov / (self.rays - 1) if self.rays > 1 else 0.0
        self.period_ns = int(round(1e9 / sc.control_rate))
        self.dt = self.period_ns * 1e-9
        self.scan_every = max(1, int(round(sc.control_rate / sc.scan_rate)))
        self.pose = sc.start
        self.applied = (0.0, 0.0)
        self.wanted = (0.0, 0.0)
        self.commands = 0
        self.k = 0
        self.contacts = 0
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.scan_pub = self.create_publisher(LaserScan, "/scan", 10)
        self.odom_pub = self.create_publisher(Odometry, "/odom", 10)
        self.clock_pub = self.create_publisher(Clock, "/clock", 10)
        self.map_pub = self.create_publisher(OccupancyGrid, "/map", latched)
        self.contact_pub = self.create_publisher(String, CONTACTS_TOPIC, QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
        stamped: bool = bool(self.declare_parameter("cmd_vel_stamped", False).value)
        self.create_subscription(TwistStamped if stamped else Twist, "/cmd_vel", self.on_cmd, reliable)
        self.publish_map(map_resolution)

    @property
    def t_ns(self) -> int:
        return self.k * self.period_ns

    def on_cmd(self, msg: Any) -> None:
        tw = msg.twist if hasattr(msg, "twist") else msg
        v, w = float(tw.linear.x), float(tw.angular.z)
        self.wanted = (v, w) if math.isfinite(v) and math.isfinite(w) else (0.0, 0.0)
        self.commands += 1

    def publish_map(self, resolution: float) -> None:
        data, res, origin = occupancy(self.sc.world, resolution)
        msg = OccupancyGrid()
        msg.header.frame_id = self.frame
        msg.header.stamp = _time_msg(0)
        msg.info.resolution = res
        msg.info.height, msg.info.width = int(data.shape[0]), int(data.shape[1])
        msg.info.origin.position.x, msg.info.origin.position.y = origin
        msg.info.origin.orientation.w = 1.0
        msg.data = data.ravel().tolist()
        self.map_pub.publish(msg)

    def clamp(self, v: float, w: float) -> tuple[float, float]:
        """The command within the scenario's limits, given the one applied last period."""
        sc, dt = self.sc, self.dt
        v = min(max(v, -sc.robot_speed), sc.robot_speed)
        w = min(max(w, -sc.max_yaw_rate), sc.max_yaw_rate)
        v0, w0 = self.applied
        v = min(max(v, v0 - sc.max_accel * dt), v0 + sc.max_accel * dt)
        w = min(max(w, w0 - sc.max_yaw_accel * dt), w0 + sc.max_yaw_accel * dt)
        return v, w

    def step(self) -> None:
        """One control period of the latest command, checked against the world."""
        v, w = self.clamp(*self.wanted)
        t0 = self.t_ns * 1e-9
        nxt = _aahp.unicycle_integrate(self.pose, (v, w), self.dt)
        self.truth.movers_at(t0)
        hit = self.truth.move(self.pose[:2], nxt[:2], t0, t0 + self.dt)
        self.pose, self.applied = (float(nxt[0]), float(nxt[1]), float(nxt[2])), (v, w)
        self.k += 1
        if hit:
            self.contacts += 1
            self.get_logger().warn(f"contact with {hit}")
            self.contact_pub.publish(String(data=json.dumps({"t": self.t_ns * 1e-9, "what": hit, "pose": list(self.pose)})))

    def publish_state(self) -> None:
        """``/odom`` (and ``/scan`` every ``scan_every`` periods), then ``/clock``."""
        for pub, msg in self.messages():
            pub.publish(msg)

    def messages(self) -> list[tuple[Any, Any]]:
        """This period's messages, in publishing order: ``/odom``, ``/scan`` (every
        ``scan_every`` periods), ``/clock`` (last: it starts the planner's tick)."""
        stamp = _time_msg(self.t_ns)
        x, y, th = self.pose
        od = Odometry()
        od.header.stamp, od.header.frame_id, od.child_frame_id = stamp, self.frame, "base_link"
        od.pose.pose.position.x, od.pose.pose.position.y = x, y
        od.pose.pose.orientation = quaternion_of(th)
        od.twist.twist.linear.x, od.twist.twist.angular.z = self.applied
        out = [(self.odom_pub, od)]
        if self.k % self.scan_every == 0:
            out.append((self.scan_pub, self.scan_msg(stamp)))
        out.append((self.clock_pub, Clock(clock=stamp)))
        return out

    def scan_msg(self, stamp: Any) -> Any:
        """The simulated lidar's scan from the robot's pose, movers where they are now."""
        sc = self.sc
        t = self.t_ns * 1e-9
        self.truth.movers_at(t)
        r = np.asarray(self.sensor.scan(self.pose, self.fov, self.rays, sc.sensor_range), dtype=np.float64)
        r = np.where(r >= sc.sensor_range, np.inf, r)  # no return
        msg = LaserScan()
        msg.header.stamp, msg.header.frame_id = stamp, "base_link"
        msg.angle_min = -0.5 * self.fov
        msg.angle_increment = self.inc
        msg.angle_max = msg.angle_min + (self.rays - 1) * self.inc
        msg.range_min, msg.range_max = 0.0, float(sc.sensor_range)
        msg.scan_time = 1.0 / sc.scan_rate
        msg.ranges = r.astype(np.float32).tolist()
        return msg

    def run(self, rate: float = 1.0, lockstep: bool = False, lockstep_timeout: float = 0.5,
            stop: Any = None, duration: float | None = None) -> None:
        """Advance until ``stop()`` is true (or ``duration`` s of simulated time)."""
        wall = time.perf_counter()
        while rclpy.ok() and not (stop is not None and stop()):
            if duration is not None and self.t_ns * 1e-9 >= duration:
                break
            seen = self.commands
            self.publish_state()
            if lockstep:
                deadline = time.perf_counter() + lockstep_timeout
                while self.commands == seen and time.perf_counter() < deadline and rclpy.ok():
                    rclpy.spin_once(self, timeout_sec=max(0.0, min(0.01, deadline - time.perf_counter())))
            else:
                wall += self.dt / rate
                while time.perf_counter() < wall and rclpy.ok():
                    rclpy.spin_once(self, timeout_sec=max(0.0, wall - time.perf_counter()))
            self.step()


def main(sc: Scenario, args: list[str] | None = None, rate: float = 1.0, lockstep: bool = False,
         lockstep_timeout: float = 0.5, map_resolution: float = 0.05, duration: float | None = None) -> int:
    """Run ``aahp_sim`` on ``sc`` until SIGINT or SIGTERM (or ``duration`` s of simulated time)."""
    import signal

    from rclpy.signals import SignalHandlerOptions  # type: ignore[import-untyped]

    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stopped: list[int] = []
    previous = {s: signal.signal(s, lambda n, _f: stopped.append(n)) for s in (signal.SIGINT, signal.SIGTERM)}
    node = SimNode(sc, map_resolution=map_resolution)
    node.get_logger().info(f"aahp_sim: {sc.name}, {'lockstep' if lockstep else f'{rate:g} x real time'}, "
                           f"{sc.control_rate:g} Hz, scans at {sc.scan_rate:g} Hz")
    try:
        node.run(rate, lockstep, lockstep_timeout, stop=lambda: bool(stopped), duration=duration)
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        node.get_logger().info(f"aahp_sim: stopped at t = {node.t_ns * 1e-9:.2f} s, {node.contacts} contacts")
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
