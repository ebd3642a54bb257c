"""The ``aahp_planner`` node: a second host of :class:`aahp.Navigator` (the first is
:func:`aahp.simulate`). It holds no planning logic: each control tick it converts the latest
messages, calls :meth:`aahp.Navigator.tick` and publishes the command.

Subscribes ``/scan``, ``/odom`` (or ``pose_topic`` plus ``/odom``), ``/goal_pose``, ``map_topic``
(``/map``, transient local) and ``plan_topic`` (``/plan``); publishes ``/cmd_vel``,
``/local_plan`` and ``/aahp/status`` (a JSON string: status, reason, pose, goal, local goal,
command, tick times). Statuses: the Navigator's ``driving``, ``recovering``, ``reached`` and
``stuck``, and the node's ``stopped`` (zero velocity: a stale or rejected input; the goal is kept
and driving resumes when the inputs are good again) and ``rejected`` (the goal is dropped: in
another frame, not finite, inside an obstacle, unreachable). Every one of them but ``driving``
and ``recovering`` publishes zero velocity; so does shutdown.
"""

from __future__ import annotations

import json
import math
import time
from typing import Any

import numpy as np
import rclpy  # type: ignore[import-untyped]
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist, TwistStamped  # type: ignore[import-untyped]
from nav_msgs.msg import OccupancyGrid, Odometry, Path  # type: ignore[import-untyped]
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor  # type: ignore[import-untyped]
from rclpy.node import Node  # type: ignore[import-untyped]
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data  # type: ignore[import-untyped]
from sensor_msgs.msg import LaserScan  # type: ignore[import-untyped]
from std_msgs.msg import String  # type: ignore[import-untyped]

from aahp import _aahp
from aahp.nav.navigator import Command, Navigator
from aahp.ros import convert
from aahp.ros.params import PARAMS, mapless_world, robot_scenario

STATUS_TOPIC = "/aahp/status"


def _descriptor(p: Any) -> ParameterDescriptor:
    d = ParameterDescriptor(description=p.description + (f" (one of: {', '.join(p.choices)})" if p.choices else ""))
    if p.range is not None:
        if isinstance(p.default, bool):
            pass
        elif isinstance(p.default, int):
            d.integer_range = [IntegerRange(from_value=int(p.range[0]), to_value=int(p.range[1]), step=1)]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(p.range[0]), to_value=float(p.range[1]), step=0.0)]
    return d


def _compose(a: tuple[float, float, float], b: tuple[float, float, float]) -> tuple[float, float, float]:
    """Pose ``b`` (in a's frame) seen from a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def _inverse(a: tuple[float, float, float]) -> tuple[float, float, float]:
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


class PlannerNode(Node):  # type: ignore[misc]
    """``aahp_planner``: see the module docs."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("aahp_planner", **kwargs)
        self.p: dict[str, Any] = {}
        for spec in PARAMS:
            self.p[spec.name] = self.declare_parameter(spec.name, spec.default, _descriptor(spec)).value
            if spec.choices and self.p[spec.name] not in spec.choices:
                raise _aahp.InvalidValueError(f"parameter {spec.name}: must be one of {spec.choices}, got {self.p[spec.name]!r}")
        p = self.p
        self.frame = str(p["global_frame"])
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.create_subscription(LaserScan, "/scan", self.on_scan, qos_profile_sensor_data)
        self.create_subscription(Odometry, "/odom", self.on_odom, qos_profile_sensor_data)
        if p["pose_topic"]:
            self.create_subscription(PoseWithCovarianceStamped, p["pose_topic"], self.on_pose, reliable)
        self.create_subscription(PoseStamped, "/goal_pose", self.on_goal, reliable)
        if p["map_topic"]:
            self.create_subscription(OccupancyGrid, p["map_topic"], self.on_map, latched)
        if p["plan_topic"]:
            self.create_subscription(Path, p["plan_topic"], self.on_plan, reliable)
        self.cmd_pub = self.create_publisher(TwistStamped if p["cmd_vel_stamped"] else Twist, "/cmd_vel", 10)
        self.local_pub = self.create_publisher(Path, "/local_plan", 10)
        self.status_pub = self.create_publisher(String, STATUS_TOPIC, reliable)
        # State: the latest inputs (receipt times on the node's clock), the goal, the navigator.
        self.scan: Any = None           # the latest good aahp.LaserScan
        self.scan_new = False
        self.scan_t = -math.inf
        self.scan_fault = ""            # why the latest scan was rejected ("" once a good one came)
        self.odom_pose: tuple[float, float, float] | None = None
        self.velocity = (0.0, 0.0)
        self.pose_t = -math.inf
        self.pose_fault = ""
        self.correction: tuple[float, float, float] | None = None if p["pose_topic"] else (0.0, 0.0, 0.0)
        self.world: Any = None
        self.plan: np.ndarray | None = None
        self.goal: tuple[float, float] | None = None
        self.nav: Navigator | None = None
        self.last_t = -math.inf
        self.scanned = False
        self.scan_ms = 0.0              # converting the latest scan (ms, wall time)
        self.last: dict[str, Any] = {}
        self.timer = self.create_timer(1.0 / float(p["control_rate"]), self.on_tick)
        self.get_logger().info(f"aahp_planner: planner {p['planner']}, radius {p['robot_radius']} m, "
                               f"{p['control_rate']} Hz, frame {self.frame}")

    # -- inputs ------------------------------------------------------------------------------

    def now(self) -> float:
        return float(self.get_clock().now().nanoseconds) * 1e-9

    def _frame_ok(self, frame: str) -> bool:
        return frame in ("", self.frame)

    def on_scan(self, msg: Any) -> None:
        t0 = time.perf_counter()
        try:
            self.scan = convert.laser_scan(msg)
        except _aahp.AahpError as e:
            self.scan_fault = f"scan rejected: {e}"
            return
        self.scan_ms = 1e3 * (time.perf_counter() - t0)
        self.scan_fault = ""
        self.scan_new = True
        self.scan_t = self.now()

    def on_odom(self, msg: Any) -> None:
        pose = convert.pose2(msg.pose.pose)
        vel = (float(msg.twist.twist.linear.x), float(msg.twist.twist.angular.z))
        if not all(math.isfinite(v) for v in (*pose, *vel)):
            self.pose_fault = f"odometry rejected: not finite (pose {pose}, velocity {vel})"
            return
        if not self.p["pose_topic"] and not self._frame_ok(msg.header.frame_id):
            self.pose_fault = f"odometry in frame {msg.header.frame_id!r}, expected {self.frame!r} (set pose_topic or global_frame)"
            return
        self.pose_fault = ""
        self.odom_pose, self.velocity, self.pose_t = pose, vel, self.now()

    def on_pose(self, msg: Any) -> None:
        """A localisation pose in the global frame: the correction from odom to the global frame."""
        pose = convert.pose2(msg.pose.pose)
        if not self._frame_ok(msg.header.frame_id) or not all(math.isfinite(v) for v in pose):
            self.pose_fault = f"pose rejected: frame {msg.header.frame_id!r} (expected {self.frame!r}) or not finite"
            return
        if self.odom_pose is None:
            return
        self.correction = _compose(pose, _inverse(self.odom_pose))

    def robot_pose(self) -> tuple[float, float, float] | None:
        if self.odom_pose is None or self.correction is None:
            return None
        return _compose(self.correction, self.odom_pose)

    def on_goal(self, msg: Any) -> None:
        g = (float(msg.pose.position.x), float(msg.pose.position.y))
        self.nav = None
        self.goal = None
        if not self._frame_ok(msg.header.frame_id):
            self.reject(f"goal in frame {msg.header.frame_id!r}, expected {self.frame!r}", g)
            return
        if not all(math.isfinite(v) for v in g):
            self.reject(f"goal {g} is not finite", g)
            return
        self.goal = g
        self.get_logger().info(f"goal ({g[0]:.2f}, {g[1]:.2f})")

    def on_map(self, msg: Any) -> None:
        try:
            if not self._frame_ok(msg.header.frame_id):
                raise _aahp.MapFormatError(f"map in frame {msg.header.frame_id!r}, expected {self.frame!r}")
            self.world = convert.grid_world(msg, int(self.p["map_lethal"]), bool(self.p["map_unknown_free"]))
        except _aahp.AahpError as e:
            self.get_logger().error(f"map ignored: {e}")
            self.publish_status("stopped" if self.goal else "idle", f"map ignored: {e}")
            return
        self.nav = None  # re-planned on the new map at the next tick
        self.get_logger().info(f"map {msg.info.width} x {msg.info.height} cells of {msg.info.resolution} m")

    def on_plan(self, msg: Any) -> None:
        pts = convert.path_points(msg)
        if not self._frame_ok(msg.header.frame_id) or len(pts) == 0 or not np.isfinite(pts).all():
            self.get_logger().warn(f"plan ignored: frame {msg.header.frame_id!r}, {len(pts)} poses")
            return
        self.plan = pts
        if self.goal is None or math.dist(self.goal, pts[-1]) > 1e-6:
            self.goal = (float(pts[-1, 0]), float(pts[-1, 1]))  # a plan is a goal too (Nav2 sends no goal_pose here)
            self.nav = None
        elif self.nav is not None:
            self.nav.follow(pts)

    # -- the tick ----------------------------------------------------------------------------

    def build(self, pose: tuple[float, float, float]) -> Navigator | None:
        assert self.goal is not None and self.scan is not None
        world = self.world if self.world is not None else mapless_world(pose[:2], self.goal, 2 * float(self.p["sensor_range"]) + 1.0)
        lidar = (self.scan.fov, self.scan.ranges.size)
        try:
            sc = robot_scenario(self.p, world, pose, self.goal, lidar)
            plan = self.plan if self.plan is not None and math.dist(self.plan[-1], self.goal) <= 1e-6 else None
            return Navigator(sc, self.p["planner"], path=plan)
        except _aahp.AahpError as e:
            self.reject(str(e), self.goal)
            return None

    def on_tick(self) -> None:
        t0 = time.perf_counter()
        if self.goal is None:
            return
        now = self.now()
        pose = self.robot_pose()
        if self.pose_fault:
            return self.stop(self.pose_fault)
        if pose is None or now - self.pose_t > self.p["pose_timeout"]:
            return self.stop("no pose yet" if pose is None else f"pose is {now - self.pose_t:.2f} s old (pose_timeout {self.p['pose_timeout']} s)")
        if self.scan_fault:
            return self.stop(self.scan_fault)
        if self.scan is None or now - self.scan_t > self.p["scan_timeout"]:
            return self.stop("no scan yet" if self.scan is None else f"scan is {now - self.scan_t:.2f} s old (scan_timeout {self.p['scan_timeout']} s)")
        if now < self.last_t:  # the clock went back (a restarted simulation): start over
            self.get_logger().warn(f"the clock went back from {self.last_t:.3f} s to {now:.3f} s: planning again")
            self.nav, self.last_t = None, -math.inf
        if self.nav is None:
            self.nav = self.build(pose)
            if self.nav is None:
                return
            self.scan_new = True  # the first tick decides from the latest scan
        scan = self.scan if self.scan_new else None
        self.scan_new = False
        t1 = time.perf_counter()
        try:
            cmd = self.nav.tick(now, pose, self.velocity, scan)
        except _aahp.AahpError as e:
            self.nav = None
            return self.stop(f"navigator: {e}")
        t2 = time.perf_counter()
        self.last_t = now
        self.scanned = scan is not None
        self.publish_cmd(cmd.v, cmd.w)
        self.publish_local(pose, cmd)
        if cmd.status in ("reached", "stuck"):
            self.publish_cmd(0.0, 0.0)
            self.get_logger().info(f"{cmd.status}: {cmd.reason}" if cmd.reason else cmd.status)
            goal, self.goal, self.nav = self.goal, None, None
            self.publish_status(cmd.status, cmd.reason, pose, goal, cmd, (t0, t1, t2))
            return
        self.publish_status(cmd.status, cmd.reason, pose, self.goal, cmd, (t0, t1, t2))

    # -- outputs -----------------------------------------------------------------------------

    def stop(self, reason: str) -> None:
        """Zero velocity and status ``stopped`` (the goal is kept)."""
        self.publish_cmd(0.0, 0.0)
        if self.last.get("reason") != reason:
            self.get_logger().warn(f"stopped: {reason}")
        self.publish_status("stopped", reason, self.robot_pose(), self.goal)

    def reject(self, reason: str, goal: Any) -> None:
        """Zero velocity, status ``rejected``, the goal dropped."""
        self.goal, self.nav = None, None
        self.publish_cmd(0.0, 0.0)
        self.get_logger().error(f"goal rejected: {reason}")
        self.publish_status("rejected", reason, self.robot_pose(), goal)

    def publish_cmd(self, v: float, w: float) -> None:
        tw = Twist()
        tw.linear.x, tw.angular.z = float(v), float(w)
        if self.p["cmd_vel_stamped"]:
            msg = TwistStamped()
            msg.header.stamp = self.get_clock().now().to_msg()
            msg.header.frame_id = self.p["robot_base_frame"]
            msg.twist = tw
            self.cmd_pub.publish(msg)
        else:
            self.cmd_pub.publish(tw)

    def publish_local(self, pose: tuple[float, float, float], cmd: Command) -> None:
        """``/local_plan``: the robot, the chosen local goal, then the reference path ahead."""
        msg = Path()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self.frame
        pts: list[tuple[float, float]] = [pose[:2]]
        if cmd.local_goal is not None:
            pts.append(cmd.local_goal)
        ref = self.nav.current_reference if self.nav is not None else None
        if ref is not None and len(ref):
            anchor = np.asarray(pts[-1])
            k = int(np.argmin(np.hypot(*(ref - anchor).T)))
            pts += [(float(x), float(y)) for x, y in ref[k + 1:]]
        for x, y in pts:
            ps = PoseStamped()
            ps.header = msg.header
            ps.pose.position.x, ps.pose.position.y = float(x), float(y)
            ps.pose.orientation.w = 1.0
            msg.poses.append(ps)
        self.local_pub.publish(msg)

    def publish_status(self, status: str, reason: str = "", pose: Any = None, goal: Any = None,
                       cmd: Command | None = None, times: tuple[float, float, float] | None = None) -> None:
        d: dict[str, Any] = {"status": status, "reason": reason, "t": self.now(),
                             "pose": None if pose is None else [round(float(v), 4) for v in pose],
                             "goal": None if goal is None else [float(v) for v in goal]}
        if cmd is not None:
            d.update(v=cmd.v, w=cmd.w, local_goal=None if cmd.local_goal is None else list(cmd.local_goal))
        if times is not None:
            t3 = time.perf_counter()
            d.update(nav_ms=1e3 * (times[2] - times[1]), node_ms=1e3 * (t3 - times[0]), scan=self.scanned,
                     scan_ms=self.scan_ms if self.scanned else 0.0)
        self.last = d
        self.status_pub.publish(String(data=json.dumps(d)))


def _executor() -> Any:
    """rclpy's events executor where there is one (half the wake-up cost of the wait-set
    executor: BENCHMARKS.md), else the single-threaded one."""
    import os

    if os.environ.get("AAHP_ROS_EXECUTOR", "events") == "events":
        try:
            from rclpy.experimental import EventsExecutor  # type: ignore[import-untyped]

            return EventsExecutor()
        except ImportError:
            pass
    from rclpy.executors import SingleThreadedExecutor  # type: ignore[import-untyped]

    return SingleThreadedExecutor()


def spin_until_signal(node: Any) -> None:
    """Spin ``node`` until SIGINT or SIGTERM (handled here, so that the node can still publish
    after the signal)."""
    import signal

    stop: list[int] = []
    previous = {sig: signal.signal(sig, lambda s, _f: stop.append(s)) for sig in (signal.SIGINT, signal.SIGTERM)}
    executor = _executor()
    executor.add_node(node)
    try:
        while not stop and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.remove_node(node)
        for sig, h in previous.items():
            signal.signal(sig, h)


def main(args: list[str] | None = None) -> int:
    """Run ``aahp_planner`` until SIGINT or SIGTERM, then publish zero velocity; ``args`` are
    ROS arguments (``--ros-args ...``)."""
    from rclpy.signals import SignalHandlerOptions  # type: ignore[import-untyped]

    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = PlannerNode()
    try:
        spin_until_signal(node)
        node.publish_cmd(0.0, 0.0)  # zero velocity on shutdown
        node.publish_status("idle", "shutdown")
        from rclpy.duration import Duration  # type: ignore[import-untyped]

        for pub in (node.cmd_pub, node.status_pub):  # let the last messages reach the base
            pub.wait_for_all_acked(Duration(seconds=1.0))
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
