"""The ROS 2 nodes in closed loop: latency through aahp_planner and episodes against simulate().

The world is ``aahp_sim``'s node run in this process in lockstep (it publishes /odom, /scan and
/clock, then waits for the planner's /cmd_vel); ``aahp ros planner`` runs in its own process on
sim time. Per tick it measures the wall time from publishing the tick's messages to receiving
the command (DDS in, the node's conversion, Navigator.tick, DDS out); the planner reports its
Navigator.tick time in /aahp/status, so the node's own share is the difference (ticks with a
scan: "scan in, cmd_vel out").

    python benches/python/ros_latency.py                                  # the CI test's world
    python benches/python/ros_latency.py --scenario factory_workers rosmap_walkers-0000

DDS stays on the machine (LOCALHOST discovery, shared-memory transport, ROS_DOMAIN_ID 90 by
default); the planner process is ended by this script.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def episode(name: str, domain: int, limit: float) -> dict:
    import numpy as np
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from rclpy.signals import SignalHandlerOptions
    from std_msgs.msg import String

    import aahp
    from aahp.ros import find_scenario, params_yaml, planner_params
    from aahp.ros.sim_node import SimNode

    sc = find_scenario(name)
    t0 = time.perf_counter()
    ref = aahp.simulate(sc, "aahp")
    sim_wall = time.perf_counter() - t0
    tmp = Path(tempfile.mkdtemp())
    (tmp / "p.yaml").write_text(params_yaml(planner_params(sc)))
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", FASTDDS_BUILTIN_TRANSPORTS="SHM", ROS_DOMAIN_ID=str(domain))
    os.environ.update({k: env[k] for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTDDS_BUILTIN_TRANSPORTS", "ROS_DOMAIN_ID")})
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
    node = SimNode(sc, context=ctx)
    status: list[dict] = []
    node.create_subscription(String, "/aahp/status", lambda m: status.append(json.loads(m.data)), 1000)
    goal_pub = node.create_publisher(PoseStamped, "/goal_pose", 10)
    log = open(tmp / "planner.log", "wb")
    proc = subprocess.Popen([sys.executable, "-m", "aahp", "ros", "planner", "--params", str(tmp / "p.yaml"), "--ros-args",
                             "-p", "use_sim_time:=true"], env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    if os.environ.get("AAHP_ROS_EXECUTOR", "events") == "events":
        from rclpy.experimental import EventsExecutor

        ex = EventsExecutor(context=ctx)
    else:
        from rclpy.executors import SingleThreadedExecutor

        ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    try:
        end = time.monotonic() + 30
        while goal_pub.get_subscription_count() == 0 and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        node.publish_state()
        ex.spin_once(timeout_sec=0.5)
        g = PoseStamped()
        g.header.frame_id = "map"
        g.pose.position.x, g.pose.position.y = sc.goal
        g.pose.orientation.w = 1.0
        goal_pub.publish(g)
        lat: list[tuple[bool, float]] = []
        path = [node.pose[:2]]
        wall = time.perf_counter()
        while node.t_ns * 1e-9 < limit:
            seen = node.commands
            scan = node.k % node.scan_every == 0
            msgs = node.messages()  # the world's work (the scan's rays) is not the node's
            t1 = time.perf_counter()
            for pub, msg in msgs:
                pub.publish(msg)
            deadline = t1 + 1.0
            while node.commands == seen and time.perf_counter() < deadline:
                ex.spin_once(timeout_sec=0.001)
            if node.commands > seen:
                lat.append((scan, time.perf_counter() - t1))
            node.step()
            path.append(node.pose[:2])
            if status and status[-1]["status"] in ("reached", "stuck", "rejected"):
                break
        wall = time.perf_counter() - wall
        for _ in range(20):
            ex.spin_once(timeout_sec=0.01)
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=10)
        ex.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    p = np.asarray(path)
    ticks = [s for s in status if "nav_ms" in s]
    out = {
        "scenario": sc.name, "outcome": status[-1]["status"] if status else "none",
        "reason": status[-1].get("reason", "") if status else "",
        "distance": float(np.hypot(*np.diff(p, axis=0).T).sum()), "end_to_goal": math.dist(p[-1], sc.goal),
        "time": node.t_ns * 1e-9, "contacts": node.contacts, "wall": wall,
        "sim_outcome": ref.outcome, "sim_distance": ref.distance, "sim_time": ref.time, "sim_wall": sim_wall,
        "sim_collisions": ref.collisions,
    }
    if lat and ticks:
        rt_scan = [1e3 * d for s, d in lat if s]
        nav_scan = [s["nav_ms"] for s in ticks if s.get("scan")]
        out.update(roundtrip_scan_ms=statistics.median(rt_scan), nav_scan_ms=statistics.median(nav_scan),
                   roundtrip_ms=statistics.median(1e3 * d for _, d in lat),
                   nav_ms=statistics.median(s["nav_ms"] for s in ticks),
                   node_ms=statistics.median(s["node_ms"] for s in ticks), ticks=len(ticks))
        out["overhead_scan_ms"] = out["roundtrip_scan_ms"] - out["nav_scan_ms"]
        # The node's own work on a scan tick: converting the scan, the tick callback around
        # Navigator.tick (publishing /cmd_vel, /local_plan, /aahp/status included).
        own = [s["scan_ms"] + s["node_ms"] - s["nav_ms"] for s in ticks if s.get("scan")]
        out["node_own_scan_ms"] = statistics.median(own)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", nargs="+", default=[str(ROOT / "tests" / "data" / "ros_wall.toml")])
    ap.add_argument("--domain", type=int, default=90)
    ap.add_argument("--limit", type=float, default=600.0, help="simulated seconds per episode at most")
    args = ap.parse_args()
    for name in args.scenario:
        r = episode(name, args.domain, args.limit)
        print(json.dumps({k: (round(v, 4) if isinstance(v, float) else v) for k, v in r.items()}), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
