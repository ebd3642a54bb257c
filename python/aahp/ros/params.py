"""The parameters of the ``aahp_planner`` node: one table, read by the node (declared with their
descriptions and ranges), by :func:`planner_params` (a scenario's robot as a parameter file) and
by :func:`robot_scenario` (the parameters and a goal as the Navigator's :class:`aahp.Scenario`).

Pure Python: no ROS import here.

>>> p = defaults()
>>> p["robot_radius"], p["planner"], p["control_rate"] == aahp.Scenario.__dataclass_fields__["control_rate"].default
(0.2, 'aahp', True)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import aahp
from aahp.nav.planners import SHORTCUTS
from aahp.studies.random_maps import LIDAR_RANGE, ROBOT_RADII
from aahp.worlds.scenario import PREDICT, RECOVERY, REPLAN, Scenario
from aahp.worlds.world import World

_F = {f.name: f.default for f in dataclasses.fields(Scenario)}


@dataclass(frozen=True)
class Param:
    """One node parameter: ``field`` is the :class:`aahp.Scenario` field it sets ("" for the
    node's own); ``range`` an inclusive ``(lo, hi)`` for numbers, ``choices`` for strings."""

    name: str
    default: Any
    description: str
    field: str = ""
    range: tuple[float, float] | None = None
    choices: tuple[str, ...] = ()


#: Every parameter of ``aahp_planner``. Scenario defaults come from the core (through
#: :class:`aahp.Scenario`); the robot's size and lidar from the real-robot kinds of
#: :mod:`aahp.random_maps` (a TurtleBot-sized robot); 0 means "derived" where it says so.
PARAMS: tuple[Param, ...] = (
    Param("planner", "aahp", "planner: " + ", ".join(SHORTCUTS), choices=tuple(SHORTCUTS)),
    Param("robot_radius", ROBOT_RADII[0], "radius of the disc robot (m)", "robot_radius", (0.01, 10.0)),
    Param("sensor_range", LIDAR_RANGE, "lidar range the planner plans with (m); returns beyond each scan's range_max "
          "are no return", "sensor_range", (0.1, 100.0)),
    Param("step_length", 0.0, "radius of the candidate circle (m); 0: max(2 r, range / 7) (Scenario.for_robot)",
          "step_length", (0.0, 100.0)),
    Param("max_speed", _F["robot_speed"], "largest forward speed (m/s)", "robot_speed", (0.01, 10.0)),
    Param("max_yaw_rate", _F["max_yaw_rate"], "largest yaw rate (rad/s)", "max_yaw_rate", (0.01, 20.0)),
    Param("max_accel", _F["max_accel"], "largest forward acceleration and braking (m/s^2)", "max_accel", (0.01, 50.0)),
    Param("max_yaw_accel", _F["max_yaw_accel"], "largest yaw acceleration (rad/s^2)", "max_yaw_accel", (0.01, 100.0)),
    Param("control_rate", _F["control_rate"], "ticks (commands) per second on the node's clock (Hz)", "control_rate",
          (1.0, 200.0)),
    Param("scan_rate", _F["scan_rate"], "the lidar's rate (Hz): the planner decides at most this often", "scan_rate",
          (0.5, 200.0)),
    Param("goal_tolerance", 0.0, "distance to the goal (m) from which the robot drives straight onto it; 0: the step",
          "goal_tolerance", (0.0, 100.0)),
    Param("recovery", "rotate", "when no candidate is feasible: 'rotate' (recover) or 'none' (stuck)", "recovery",
          choices=tuple(r for r in RECOVERY if r != "auto")),
    Param("replan", _F["replan"], "re-run A* on the map plus what the scans saw when the path is blocked", "replan",
          choices=REPLAN),
    Param("predict", _F["predict"], "moving obstacles tracked from the scans: 'auto', 'linear' or 'none'", "predict",
          choices=PREDICT),
    Param("dwell", _F["dwell"], "seconds a stop at a candidate must stay clear of tracked movers", "dwell", (0.0, 60.0)),
    Param("dwell_go_on", _F["dwell_go_on"], "a move is also safe when going on at its velocity for the dwell stays clear",
          "dwell_go_on"),
    Param("lead_time", _F["lead_time"], "seconds the target must be clear of tracked movers: turned onto the nearest "
          "clear heading otherwise (0: off)", "lead_time", (0.0, 60.0)),
    Param("scan_timeout", 0.5, "zero velocity when the last good scan is older than this (s, node clock)",
          range=(0.01, 60.0)),
    Param("pose_timeout", 0.5, "zero velocity when the last pose is older than this (s, node clock)", range=(0.01, 60.0)),
    Param("global_frame", "map", "frame of the poses, the goal, the map and the plan"),
    Param("robot_base_frame", "base_link", "frame_id of the TwistStamped commands"),
    Param("pose_topic", "", "a geometry_msgs/PoseWithCovarianceStamped topic (e.g. /amcl_pose) giving the pose in "
          "global_frame, composed with /odom; empty: /odom's pose is in global_frame"),
    Param("map_topic", "/map", "nav_msgs/OccupancyGrid of the world A* plans on (transient local); empty: no map"),
    Param("plan_topic", "/plan", "nav_msgs/Path to follow instead of our A* path; empty: never"),
    Param("cmd_vel_stamped", False, "publish geometry_msgs/TwistStamped instead of Twist"),
    Param("map_lethal", 100, "map cells of at least this value are obstacles", range=(1, 100)),
    Param("map_unknown_free", False, "unknown (-1) map cells are free (default: obstacles)"),
)

BY_NAME = {p.name: p for p in PARAMS}


def defaults() -> dict[str, Any]:
    """``{name: default}`` of every parameter."""
    return {p.name: p.default for p in PARAMS}


def planner_params(sc: Scenario, planner: str = "aahp") -> dict[str, Any]:
    """The parameters that give ``aahp_planner`` the robot of ``sc`` (its size, limits, rates
    and planning settings), for a parameter file.

    >>> sc = aahp.Scenario.for_robot(aahp.World(size=(10, 6)), (1, 1, 0), (9, 1), radius=0.3, lidar_range=4.0)
    >>> p = planner_params(sc)
    >>> p["robot_radius"], p["step_length"], p["sensor_range"]
    (0.3, 0.6, 4.0)
    """
    out = defaults()
    out["planner"] = planner
    for p in PARAMS:
        if not p.field:
            continue
        v = getattr(sc, p.field)
        if p.field == "step_length":
            v = sc.step
        elif p.field == "goal_tolerance":
            v = sc.tolerance
        elif p.field == "recovery":
            v = sc.recovery_mode
        out[p.name] = type(p.default)(v)
    return out


def params_yaml(params: dict[str, Any], node: str = "aahp_planner") -> str:
    """A parameter file in the form Nav2's are (``node: ros__parameters: {...}``)."""
    import yaml

    return str(yaml.safe_dump({node: {"ros__parameters": dict(params)}}, sort_keys=False))


def robot_scenario(
    params: dict[str, Any],
    world: World,
    start: tuple[float, float, float],
    goal: tuple[float, float],
    lidar: tuple[float, int],
) -> Scenario:
    """The Navigator's scenario on the robot: ``Scenario.for_robot`` of the parameters, unicycle
    kinematics, decisions from the scans, the lidar ``(fov, rays)`` of the scans received.

    Raises
    ------
    ScenarioError
        For a start or goal outside the map or inside an obstacle (the message says which).
    """
    fields = {p.field: params[p.name] for p in PARAMS if p.field and p.field not in ("robot_radius", "sensor_range", "step_length")}
    if not fields.get("goal_tolerance"):
        fields.pop("goal_tolerance", None)
    step = params["step_length"] or None
    fov, rays = lidar
    return Scenario.for_robot(
        world, start, goal, radius=params["robot_radius"], lidar_range=params["sensor_range"], step_length=step,
        kinematics="unicycle", sensing="scan", lidar_fov=min(float(fov), 2 * math.pi), lidar_rays=int(rays),
        name="aahp_planner", **fields,
    )


def mapless_world(start: tuple[float, float], goal: tuple[float, float], pad: float) -> World:
    """A world without obstacles around ``start`` and ``goal`` (``pad`` m beyond both): the map
    of a robot that has none (decisions come from the scans; the reference is the straight line)."""
    x0, x1 = min(start[0], goal[0]) - pad, max(start[0], goal[0]) + pad
    y0, y1 = min(start[1], goal[1]) - pad, max(start[1], goal[1]) + pad
    return World(size=(x1 - x0, y1 - y0), origin=(x0, y0))


__all__ = ["BY_NAME", "PARAMS", "Param", "defaults", "mapless_world", "params_yaml", "planner_params", "robot_scenario"]
