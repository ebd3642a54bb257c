"""The robot's world: a rectangular map whose border is an obstacle, plus obstacles.

A :class:`World` holds :class:`Rect`, :class:`Circle` and :class:`Polygon` obstacles (or the
occupied cells of an occupancy grid) in one BVH of the Rust core and answers the queries every
planning step needs: lidar ranges (:meth:`World.cast_rays`, :meth:`World.scan`), clearance
(:meth:`World.clearance`), line of sight (:meth:`World.segment_clearance`,
:meth:`World.shortcut_path`) and rasterisation to a :class:`GridMap` for A*.

Rules (the full list is in ``docs/world.md``):

- the map is ``origin .. origin + size``; everything outside its open interior is obstacle;
- obstacles are closed sets: a point on a boundary has clearance 0, a ray starting there range 0;
- obstacles may extend beyond the map (or lie outside it), which changes nothing;
- ranges and clearances are exact up to floating-point rounding; a ray passing within 1e-10 m of
  a corner counts as touching it.

>>> import aahp
>>> w = aahp.World(size=(10, 10), obstacles=[aahp.Rect(4, 0, 5, 10)])
>>> float(w.cast_rays((1, 5), [0.0], 100.0)[0])
3.0
>>> w.clearance((2.5, 5.0))
1.5
"""

from __future__ import annotations

import numbers
import operator
import os
from dataclasses import dataclass
from typing import Any, Iterable, Union, overload

import numpy as np
import numpy.typing as npt

from aahp import _aahp

__all__ = [
    "Circle",
    "GridMap",
    "Obstacle",
    "Polygon",
    "Rect",
    "World",
    "scan_angles",
    "wrap_angle",
]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


def _real(x: Any, name: str) -> float:
    """A real number as float; anything else is an InvalidValueError naming ``name``."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (numbers.Real, np.number)):
        raise _aahp.InvalidValueError(f"{name} must be a real number, got {x!r}")
    if isinstance(x, np.complexfloating):
        raise _aahp.InvalidValueError(f"{name} must be a real number, got {x!r}")
    return float(x)


def _array(x: Any, name: str) -> FloatArray:
    """``x`` as a C-contiguous float64 array; ragged or non-numeric input is a ShapeError."""
    try:
        a = np.asarray(x)
    except (TypeError, ValueError) as e:
        raise _aahp.ShapeError(f"{name} is not a rectangular array: {e}") from None
    if a.dtype.kind not in "iuf":
        raise _aahp.ShapeError(f"{name} must be a real numeric array, got dtype {a.dtype}")
    return np.asarray(a, dtype=np.float64, order="C")


def _vec(x: Any, n: int, name: str) -> list[float]:
    a = _array(x, name)
    if a.shape != (n,):
        raise _aahp.ShapeError(f"{name} must have shape ({n},), got {a.shape}")
    return [float(v) for v in a]


def _vec2(x: Any, name: str) -> tuple[float, float]:
    a, b = _vec(x, 2, name)
    return (a, b)


def _vec3(x: Any, name: str) -> tuple[float, float, float]:
    a, b, c = _vec(x, 3, name)
    return (a, b, c)


def _points(x: Any, name: str) -> tuple[FloatArray, bool]:
    """``(n, 2)`` points, and whether the input was a single ``(2,)`` point."""
    a = _array(x, name)
    if a.shape == (2,):
        return a.reshape(1, 2), True
    if a.ndim != 2 or a.shape[1] != 2:
        raise _aahp.ShapeError(f"{name} must have shape (n, 2) or (2,), got {a.shape}")
    return a, False


def wrap_angle(a: float) -> float:
    """Wrap an angle to ``(-pi, pi]``.

    >>> import math
    >>> wrap_angle(-math.pi) == math.pi
    True
    """
    return _aahp.wrap_angle(_real(a, "angle"))


def scan_angles(theta: float, fov: float, n_rays: int) -> FloatArray:
    """The ray angles of :meth:`World.scan`: ``theta - fov/2 + i * fov/(n-1)``; ``[theta]`` if n = 1.

    >>> scan_angles(0.0, 2.0, 3).tolist()
    [-1.0, 0.0, 1.0]
    """
    n = operator.index(n_rays)
    if n <= 1:
        return np.full(max(n, 0), float(theta))
    step = float(fov) / (n - 1)
    return np.asarray(float(theta) - 0.5 * float(fov) + np.arange(n) * step, dtype=np.float64)


# ---- obstacles --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle ``[x0, x1] x [y0, y1]`` (needs ``x0 < x1``, ``y0 < y1``).

    >>> Rect(1, 2, 3, 4).width
    2.0
    """

    x0: float
    y0: float
    x1: float
    y1: float

    def __post_init__(self) -> None:
        for f in ("x0", "y0", "x1", "y1"):
            object.__setattr__(self, f, _real(getattr(self, f), f"Rect.{f}"))

    @property
    def width(self) -> float:
        """``x1 - x0``."""
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        """``y1 - y0``."""
        return self.y1 - self.y0

    def _flat(self) -> tuple[str, list[float]]:
        return ("rect", [self.x0, self.y0, self.x1, self.y1])


@dataclass(frozen=True)
class Circle:
    """A disc of radius ``r > 0`` centred on ``(cx, cy)``.

    >>> Circle(0, 0, 2).r
    2.0
    """

    cx: float
    cy: float
    r: float

    def __post_init__(self) -> None:
        for f in ("cx", "cy", "r"):
            object.__setattr__(self, f, _real(getattr(self, f), f"Circle.{f}"))

    def _flat(self) -> tuple[str, list[float]]:
        return ("circle", [self.cx, self.cy, self.r])


@dataclass(frozen=True)
class Polygon:
    """A simple polygon (convex or not) from ``(x, y)`` vertices in either order.

    A closing vertex equal to the first and repeated consecutive vertices are ignored; at least
    3 distinct vertices, non-zero area and no self-intersection are required (checked when a
    :class:`World` is built).

    >>> len(Polygon([(0, 0), (2, 0), (1, 1)]).points)
    3
    """

    points: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        a = _array(self.points, "Polygon.points")
        if a.ndim != 2 or a.shape[1] != 2:
            raise _aahp.ShapeError(f"Polygon.points must have shape (k, 2), got {a.shape}")
        object.__setattr__(self, "points", tuple((float(x), float(y)) for x, y in a))

    def _flat(self) -> tuple[str, list[float]]:
        return ("polygon", [c for p in self.points for c in p])


Obstacle = Union[Rect, Circle, Polygon]


def _from_flat(kind: str, d: list[float]) -> Obstacle:
    if kind == "rect":
        return Rect(*d)
    if kind == "circle":
        return Circle(*d)
    return Polygon(tuple(zip(d[0::2], d[1::2])))


# ---- grids ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GridMap:
    """An occupancy grid placed in the world: what A* plans on.

    ``occupied[row, col]`` covers ``x in origin[0] + [col, col + 1) * resolution`` and
    ``y in origin[1] + [row, row + 1) * resolution``: row 0 is the *bottom* row (plot with
    ``imshow(..., origin="lower")``).

    >>> g = GridMap(np.zeros((2, 3), bool), 0.5, (1.0, 0.0))
    >>> g.world_to_cell((2.2, 0.7)).tolist()
    [1, 2]
    >>> g.cell_to_world((1, 2)).tolist()
    [2.25, 0.75]
    """

    occupied: BoolArray
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        r, c = self.occupied.shape
        return int(r), int(c)

    def world_to_cell(self, points: Any) -> npt.NDArray[np.int64]:
        """``(row, col)`` of the cells containing ``points`` ((n, 2) -> (n, 2), (2,) -> (2,)).

        Cells are not clipped: points outside the grid give indices outside ``shape``.
        """
        p, single = _points(points, "points")
        col = np.floor((p[:, 0] - self.origin[0]) / self.resolution)
        row = np.floor((p[:, 1] - self.origin[1]) / self.resolution)
        cells = np.stack([row, col], axis=1).astype(np.int64)
        return cells[0] if single else cells

    def cell_to_world(self, cells: Any) -> FloatArray:
        """Centres ``(x, y)`` of ``(row, col)`` cells ((n, 2) -> (n, 2), (2,) -> (2,))."""
        c, single = _points(cells, "cells")
        x = self.origin[0] + (c[:, 1] + 0.5) * self.resolution
        y = self.origin[1] + (c[:, 0] + 0.5) * self.resolution
        out = np.stack([x, y], axis=1)
        return out[0] if single else out

    def contains_cell(self, cells: Any) -> npt.NDArray[np.bool_]:
        """Whether ``(row, col)`` cells lie inside the grid ((n, 2) -> (n,), (2,) -> 0-d)."""
        c, single = _points(cells, "cells")
        rows, cols = self.shape
        ok = (c[:, 0] >= 0) & (c[:, 0] < rows) & (c[:, 1] >= 0) & (c[:, 1] < cols)
        return ok[0] if single else ok


# ---- the world --------------------------------------------------------------------------------


class World:
    """A rectangular map (its border is an obstacle) with obstacles, held by the Rust core.

    Parameters
    ----------
    size : (float, float)
        ``(w, h)`` in metres, both ``> 0``.
    obstacles : iterable of Rect, Circle, Polygon
        The obstacles; validated by the core (``GeometryError`` for a non-positive radius,
        ``x0 >= x1``, a polygon with fewer than 3 points or self-intersecting;
        ``InvalidValueError`` for NaN or inf).
    origin : (float, float)
        Lower-left corner of the map; the map is ``origin .. origin + size``.

    Examples
    --------
    >>> w = World(size=(20, 10), obstacles=[Circle(10, 5, 2), Polygon([(2, 2), (4, 2), (3, 4)])])
    >>> w.size, len(w.obstacles)
    ((20.0, 10.0), 2)
    >>> round(float(w.scan((5, 5, 0.0), fov=0.0, n_rays=1, max_range=50.0)[0]), 9)
    3.0
    """

    __slots__ = ("_core", "_obstacles", "_grid")

    def __init__(
        self,
        size: tuple[float, float] | Any,
        obstacles: Iterable[Obstacle] = (),
        origin: tuple[float, float] | Any = (0.0, 0.0),
    ) -> None:
        size_ = _vec2(size, "size")
        origin_ = _vec2(origin, "origin")
        obs = tuple(obstacles)
        for i, o in enumerate(obs):
            if not isinstance(o, (Rect, Circle, Polygon)):
                raise _aahp.ShapeError(
                    f"obstacle {i} is a {type(o).__name__}, expected aahp.Rect, aahp.Circle or "
                    "aahp.Polygon"
                )
        core = _aahp.WorldCore(size_, origin_, [o._flat() for o in obs])
        self._core: _aahp.WorldCore = core
        self._obstacles: tuple[Obstacle, ...] | None = obs
        self._grid: GridMap | None = None

    @classmethod
    def _wrap(cls, core: _aahp.WorldCore, grid: GridMap | None) -> World:
        w = cls.__new__(cls)
        w._core = core
        w._obstacles = None
        w._grid = grid
        return w

    # -- construction from grids and map files --

    @classmethod
    def from_grid(
        cls, occupied: Any, resolution: float = 1.0, origin: tuple[float, float] | Any = (0.0, 0.0)
    ) -> World:
        """An occupancy-grid world: occupied cells are obstacles, the grid's extent is the map.

        ``occupied`` is a bool ``(rows, cols)`` array with row 0 at the bottom (``y`` grows with
        the row). Runs of occupied cells are merged into rectangles.

        >>> occ = np.zeros((4, 6), bool); occ[1:3, 2:4] = True
        >>> w = World.from_grid(occ, resolution=0.5)
        >>> w.size, len(w.obstacles)
        ((3.0, 2.0), 1)
        """
        occ = np.asarray(occupied)
        if occ.dtype != np.bool_:
            if occ.dtype.kind not in "iu" or not np.isin(occ, (0, 1)).all():
                raise _aahp.ShapeError(
                    f"occupied must be a bool array (or 0/1 integers), got dtype {occ.dtype}"
                )
        if occ.ndim != 2:
            raise _aahp.ShapeError(f"occupied must be 2-D (rows, cols), got shape {occ.shape}")
        # A read-only copy: the world owns its grid (pickling rebuilds the world from it).
        occ = np.array(occ, dtype=np.bool_, order="C")
        occ.flags.writeable = False
        res = _real(resolution, "resolution")
        org = _vec2(origin, "origin")
        core = _aahp.WorldCore.from_grid(occ, res, org)
        return cls._wrap(core, GridMap(occ, res, org))

    @classmethod
    def from_ros_map(
        cls, yaml_path: str | os.PathLike[str], unknown: str = "occupied", lethal: int = 100
    ) -> World:
        """A world from a ROS ``map_server`` / Nav2 YAML + image pair (rules: ``docs/maps.md``).

        Cells of value ``>= lethal`` (default: only "occupied", 100) are obstacles; unknown
        cells (-1) are obstacles when ``unknown="occupied"`` (the safe default) or free when
        ``unknown="free"``. World coordinates are map_server's: ``origin: [x, y, yaw]`` is the
        world pose of the lower-left corner of cell (0, 0) (see :func:`aahp.maps.map_to_world`).

        - yaw within 1e-9 of a multiple of pi/2: an occupancy-grid world (the bitmap turned by
          transposing and flipping, the corner shifted), with :attr:`grid` set;
        - any other yaw: the merged blocked cells as rotated rectangles (:class:`Polygon`) in
          the map's axis-aligned bounding box, the parts of the box outside the map blocked;
          :attr:`grid` is None.

        >>> import pathlib, tempfile
        >>> d = pathlib.Path(tempfile.mkdtemp())
        >>> _ = (d / "m.pgm").write_bytes(b"P2 2 1 255 0 255")  # col 0 black, col 1 white
        >>> _ = (d / "m.yaml").write_text(
        ...     "image: m.pgm\\nresolution: 1.0\\norigin: [0, 0, 3.14159265358979]\\nnegate: 0\\n"
        ...     "occupied_thresh: 0.65\\nfree_thresh: 0.196\\n")
        >>> w = World.from_ros_map(d / "m.yaml")
        >>> w.bounds, w.clearance((-0.5, -0.5)) == 0.0, w.clearance((-1.5, -0.5)) > 0.0
        ((-2.0, -1.0, 0.0, 0.0), True, True)
        """
        from aahp.worlds import maps

        m = maps.read_ros_map(yaml_path)
        return cls.from_occupancy(m.occupancy, m.resolution, m.origin, unknown=unknown, lethal=lethal)

    @classmethod
    def from_occupancy(
        cls,
        occupancy: Any,
        resolution: float,
        origin: tuple[float, float, float] | Any = (0.0, 0.0, 0.0),
        unknown: str = "occupied",
        lethal: int = 100,
    ) -> World:
        """A world from an occupancy array in the ``nav_msgs/OccupancyGrid`` convention.

        ``occupancy`` is an integer ``(rows, cols)`` array, row 0 at the bottom (the grid's
        ``data`` reshaped to ``(height, width)``), values -1 (unknown) or 0-100; ``origin`` is
        ``(x, y, yaw)``, the pose of the lower-left corner of cell (0, 0). Cells of value
        ``>= lethal`` are obstacles, unknown ones too unless ``unknown="free"``; any yaw is
        accepted, as in :meth:`from_ros_map`.

        >>> w = World.from_occupancy(np.array([[0, 100], [0, 0]], np.int8), 0.5, (1.0, 0.0, 0.0))
        >>> w.bounds, w.clearance((1.75, 0.25)) == 0.0
        ((1.0, 0.0, 2.0, 1.0), True)
        """
        from aahp.worlds import maps

        res = _real(resolution, "resolution")
        o = _vec3(origin, "origin")
        blocked = maps.occupancy_to_blocked(occupancy, unknown=unknown, lethal=lethal)
        if blocked.ndim != 2:
            raise _aahp.ShapeError(f"occupancy must be 2-D (rows, cols), got shape {blocked.shape}")
        k = maps.quarter_turns(o[2])
        if k is not None:
            grid, corner = maps.turn_grid(blocked, res, o[:2], k)
            return cls.from_grid(grid, res, corner)
        size, corner, obstacles = maps.rotated_obstacles(blocked, res, o)
        return cls._wrap(_aahp.WorldCore(size, corner, obstacles), None)

    @classmethod
    def from_movingai(cls, map_path: str | os.PathLike[str], cell_size: float = 1.0) -> World:
        """A world from a MovingAI ``.map`` (``.``, ``G``, ``S`` passable, all else blocked).

        File row ``y`` (counted from the top) is grid row ``y``, column ``x`` is column ``x``:
        the ``.scen`` cell ``(x, y)`` has its centre at ``((x + 0.5) c, (y + 0.5) c)``. The map
        therefore appears mirrored top-to-bottom when plotted with ``y`` up.
        """
        from aahp.worlds import maps

        return cls.from_grid(maps.read_movingai(map_path), cell_size, (0.0, 0.0))

    @classmethod
    def from_image(
        cls,
        path: str | os.PathLike[str],
        resolution: float,
        origin: tuple[float, float] | Any = (0.0, 0.0),
        *,
        negate: bool = False,
        occupied_thresh: float = 0.65,
        free_thresh: float = 0.196,
        unknown: str = "occupied",
    ) -> World:
        """A world from an occupancy image (PNG, PGM, ...), classified like ROS trinary maps.

        A pixel of brightness ``v`` in ``[0, 255]`` has occupancy ``p = (255 - v) / 255``
        (``v / 255`` with ``negate``): ``p > occupied_thresh`` is an obstacle, ``p < free_thresh``
        free, anything between unknown (see ``unknown``). Image row ``y`` is map row
        ``h - 1 - y``: the picture appears upright with ``y`` up.
        """
        from aahp.worlds import maps

        occ = maps.read_occupancy_image(
            path, negate=negate, occupied_thresh=occupied_thresh, free_thresh=free_thresh
        )
        blocked = maps.occupancy_to_blocked(occ, unknown=unknown)
        return cls.from_grid(blocked, resolution, origin)

    # -- properties --

    @property
    def size(self) -> tuple[float, float]:
        """``(w, h)`` of the map."""
        return self._core.size

    @property
    def origin(self) -> tuple[float, float]:
        """Lower-left corner of the map."""
        return self._core.origin

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(x0, y0, x1, y1)`` of the map."""
        (x, y), (w, h) = self.origin, self.size
        return (x, y, x + w, y + h)

    @property
    def obstacles(self) -> tuple[Obstacle, ...]:
        """The obstacles as given, or for a grid world the merged :class:`Rect` cells."""
        if self._obstacles is None:
            self._obstacles = tuple(_from_flat(k, d) for k, d in self._core.obstacles())
        return self._obstacles

    @property
    def grid(self) -> GridMap | None:
        """For a world built from a grid or map file, the occupancy it was built from."""
        return self._grid

    @property
    def core(self) -> _aahp.WorldCore:
        """The compiled world handle (for other bindings)."""
        return self._core

    # -- queries --

    def cast_rays(self, origin: Any, angles: Any, max_range: float) -> FloatArray:
        """Ranges of rays from ``origin`` (2,) at ``angles`` (n,) -> (n,) float64.

        A range is the distance to the first obstacle or border point, or ``max_range`` when
        nothing is closer; 0 when ``origin`` is inside an obstacle (or on its boundary) or not
        strictly inside the map. ``max_range`` may be ``inf``; it must not be negative.

        >>> import math
        >>> w = World(size=(10, 10))
        >>> w.cast_rays((2, 5), [0.0, math.pi], 100.0).round(12).tolist()
        [8.0, 2.0]
        """
        o = _vec2(origin, "origin")
        a = _array(angles, "angles")
        if a.ndim == 0:
            a = a.reshape(1)
        if a.ndim != 1:
            raise _aahp.ShapeError(f"angles must have shape (n,), got {a.shape}")
        return self._core.cast_rays(o, a, _real(max_range, "max_range"))

    def cast_ray(self, origin: Any, angle: float, max_range: float) -> float:
        """One ray of :meth:`cast_rays`, as a float."""
        return float(self.cast_rays(origin, [_real(angle, "angle")], max_range)[0])

    def scan(self, pose: Any, fov: float, n_rays: int, max_range: float) -> FloatArray:
        """A lidar scan from ``pose = (x, y, theta)``: (n_rays,) ranges at :func:`scan_angles`.

        ``fov`` must be in ``[0, 2 pi]``; ``n_rays >= 0``.

        >>> import math
        >>> w = World(size=(10, 10))
        >>> w.scan((5, 5, 0.0), fov=math.pi, n_rays=3, max_range=100.0).round(12).tolist()
        [5.0, 5.0, 5.0]
        """
        p = _vec3(pose, "pose")
        n = _count(n_rays, "n_rays")
        return self._core.scan(p, _real(fov, "fov"), n, _real(max_range, "max_range"))

    @overload
    def clearance(self, points: tuple[float, float]) -> float: ...
    @overload
    def clearance(self, points: Any) -> FloatArray | float: ...
    def clearance(self, points: Any) -> FloatArray | float:
        """Distance to the nearest obstacle or the border: (n, 2) -> (n,), one (2,) point -> float.

        0 inside or on an obstacle and on or outside the border.

        >>> w = World(size=(10, 10), obstacles=[Circle(5, 5, 1)])
        >>> w.clearance([(5, 8), (5, 5)]).tolist()
        [2.0, 0.0]
        """
        p, single = _points(points, "points")
        c = self._core.clearance(p)
        return float(c[0]) if single else c

    def segment_clearance(self, starts: Any, ends: Any) -> FloatArray | float:
        """Least clearance along straight segments: (n, 2), (n, 2) -> (n,); (2,), (2,) -> float.

        0 when a segment touches an obstacle or leaves the map. A disc robot of radius ``r``
        can slide along a segment without contact iff its segment clearance is ``> r``.

        >>> w = World(size=(10, 10), obstacles=[Rect(4, 4, 6, 6)])
        >>> w.segment_clearance((1, 5), (9, 5)), w.segment_clearance((2, 2), (8, 2))
        (0.0, 2.0)
        """
        a, single_a = _points(starts, "starts")
        b, single_b = _points(ends, "ends")
        c = self._core.segment_clearance(a, b)
        return float(c[0]) if single_a and single_b else c

    def shortcut_path(self, points: Any, radius: float) -> FloatArray:
        """Greedy line-of-sight shortcut of a polyline (k, 2) -> (m, 2), m <= k.

        Walking from the first point, a point is kept only when the straight segment from the
        last kept point to the point after it would come closer than ``radius`` to an obstacle.

        >>> w = World(size=(10, 10))
        >>> w.shortcut_path([(1, 1), (2, 1), (3, 2), (4, 4)], 0.5).tolist()
        [[1.0, 1.0], [4.0, 4.0]]
        """
        p, _ = _points(points, "points")
        return self._core.shortcut_path(p, _real(radius, "radius"))

    def rasterize(self, resolution: float, inflate: float = 0.0) -> GridMap:
        """The configuration-space grid: a cell is occupied iff its centre's clearance <= inflate.

        The grid starts at the world origin, with ``ceil(w / resolution)`` columns and
        ``ceil(h / resolution)`` rows (a quotient within 1e-9 of an integer counts as it).

        >>> w = World(size=(4, 2), obstacles=[Rect(2, 0, 3, 2)])
        >>> w.rasterize(1.0).occupied.astype(int).tolist()
        [[0, 0, 1, 0], [0, 0, 1, 0]]
        """
        occ, res, origin = self._core.rasterize(
            _real(resolution, "resolution"), _real(inflate, "inflate")
        )
        return GridMap(occ, res, origin)

    # -- Python protocol --

    def __len__(self) -> int:
        return len(self._core)

    def __repr__(self) -> str:
        kind = "grid world" if self._grid is not None else "world"
        (w, h), (x, y) = self.size, self.origin
        return f"<aahp {kind} {w:g} x {h:g} m at ({x:g}, {y:g}), {len(self)} obstacles>"

    def __reduce__(self) -> tuple[Any, ...]:
        if self._grid is not None:
            g = self._grid
            return (World.from_grid, (g.occupied, g.resolution, g.origin))
        return (World, (self.size, self.obstacles, self.origin))


def _count(n: Any, name: str) -> int:
    try:
        k = operator.index(n)
    except TypeError:
        raise _aahp.InvalidValueError(f"{name} must be an integer, got {n!r}") from None
    if k < 0:
        raise _aahp.InvalidValueError(f"{name} must be >= 0, got {k}")
    return k

