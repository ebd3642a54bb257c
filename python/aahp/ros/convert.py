"""Messages to aahp values and back. Reading a message only touches its fields (any object with
them will do); building one needs the message modules, imported inside each function.

>>> round(yaw_of(quaternion_of(1.0)), 12)
1.0
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aahp.nav.navigator import LaserScan
from aahp.worlds.world import World


def yaw_of(q: Any) -> float:
    """The yaw (rad) of a ``geometry_msgs/Quaternion`` (rotation about z of a planar pose)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def quaternion_of(yaw: float) -> Any:
    """The ``geometry_msgs/Quaternion`` of a rotation by ``yaw`` about z."""
    from geometry_msgs.msg import Quaternion  # type: ignore[import-untyped]

    return Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))


def pose2(p: Any) -> tuple[float, float, float]:
    """``(x, y, theta)`` of a ``geometry_msgs/Pose``."""
    return (float(p.position.x), float(p.position.y), yaw_of(p.orientation))


def stamp_s(stamp: Any) -> float:
    """A ``builtin_interfaces/Time`` in seconds."""
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def laser_scan(msg: Any) -> LaserScan:
    """An :class:`aahp.LaserScan` of a ``sensor_msgs/LaserScan`` (its ``angle_max`` checked
    against the number of ranges).

    Raises
    ------
    InvalidValueError
        For an empty scan, ranges whose number disagrees with the angles, non-finite angles.
    """
    return LaserScan(
        np.asarray(msg.ranges, dtype=np.float64), angle_min=float(msg.angle_min), angle_increment=float(msg.angle_increment),
        range_max=float(msg.range_max), range_min=float(msg.range_min), angle_max=float(msg.angle_max),
    )


def grid_world(msg: Any, lethal: int = 100, unknown_free: bool = False) -> World:
    """The world of a ``nav_msgs/OccupancyGrid`` (:meth:`aahp.World.from_occupancy`)."""
    info = msg.info
    occ = np.asarray(msg.data, dtype=np.int8)
    if occ.size != info.width * info.height or occ.size == 0:
        from aahp import _aahp

        raise _aahp.MapFormatError(f"OccupancyGrid: {occ.size} cells for {info.width} x {info.height}")
    occ = occ.reshape(info.height, info.width)
    return World.from_occupancy(occ, float(info.resolution), pose2(info.origin),
                                unknown="free" if unknown_free else "occupied", lethal=lethal)


def occupancy(world: World, resolution: float) -> tuple[np.ndarray, float, tuple[float, float]]:
    """``(data (rows, cols) int8 of 0/100, resolution, origin)`` of a world: its own grid, or
    a world of shapes rasterized at ``resolution`` (a cell is occupied when its centre is in
    an obstacle)."""
    grid = world.grid if world.grid is not None else world.rasterize(resolution)
    data = np.where(grid.occupied, 100, 0).astype(np.int8)
    return data, float(grid.resolution), (float(grid.origin[0]), float(grid.origin[1]))


def path_points(msg: Any) -> np.ndarray:
    """The ``(M, 2)`` positions of a ``nav_msgs/Path``."""
    return np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses], dtype=np.float64).reshape(-1, 2)


__all__ = ["grid_world", "laser_scan", "occupancy", "path_points", "pose2", "quaternion_of", "stamp_s", "yaw_of"]
