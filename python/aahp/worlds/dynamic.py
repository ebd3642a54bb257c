"""A world that changes: moving obstacles (workers, other robots) and their motion in time.

A :class:`Mover` with ``policy="route"`` (the default) is a shape that walks a polyline of
waypoints at a constant speed, back and forth (``"pingpong"``) or round a closed loop
(``"loop"``). Its shape's centre starts where the shape is given and then visits the waypoints
in order. A mover with ``policy="orca"`` or ``"social-force"`` is a person who reacts: a disc
that walks to its ``goal`` and gives way to the other movers, the walls and (``sees_robot``) the
robot; its motion exists only in a simulation (:mod:`aahp.crowd` steps it, ``Result.movers``
records it), so outside one it stands at its start. Time advances by ``step / robot_speed``
per robot step; the lidar sees movers where they are at the start of a step, and the
simulation checks the robot's swept disc against every mover's motion during the step
(:func:`aahp.sim.simulate`).

>>> import aahp
>>> m = aahp.Mover(aahp.Circle(0, 0, 0.3), waypoints=[(4, 0)], speed=1.0)
>>> m.center_at(1.0), m.center_at(5.0)
((1.0, 0.0), (3.0, 0.0))
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from aahp import _aahp
from aahp.worlds.world import Circle, Obstacle, Polygon, Rect

MODES = ("pingpong", "loop")
#: How a mover moves: along its waypoints in closed form, or reacting (:mod:`aahp.crowd`).
POLICIES = ("route", "orca", "social-force")


def _center(shape: Obstacle) -> tuple[float, float]:
    if isinstance(shape, Circle):
        return (shape.cx, shape.cy)
    if isinstance(shape, Rect):
        return (0.5 * (shape.x0 + shape.x1), 0.5 * (shape.y0 + shape.y1))
    xs = [p[0] for p in shape.points]
    ys = [p[1] for p in shape.points]
    return (sum(xs) / len(xs), sum(ys) / len(ys))


def translate(shape: Obstacle, dx: float, dy: float) -> Obstacle:
    """``shape`` moved by ``(dx, dy)``.

    >>> translate(Circle(1, 1, 0.5), 2, 0)
    Circle(cx=3.0, cy=1.0, r=0.5)
    """
    if isinstance(shape, Circle):
        return Circle(shape.cx + dx, shape.cy + dy, shape.r)
    if isinstance(shape, Rect):
        return Rect(shape.x0 + dx, shape.y0 + dy, shape.x1 + dx, shape.y1 + dy)
    return Polygon(tuple((x + dx, y + dy) for x, y in shape.points))


@dataclass(frozen=True)
class Mover:
    """A moving obstacle.

    Parameters
    ----------
    shape : Circle, Rect or Polygon
        The obstacle at time 0 (a Circle for a reactive policy).
    waypoints : sequence of (x, y)
        ``"route"``: positions its centre visits after the start (at least one; finite). A
        reactive mover: optional via points it heads for before its goal (the crowd adds a route
        round the map's walls when the straight line to the goal is blocked).
    speed : float
        m/s, >= 0 (0: standing still); a reactive mover's preferred speed, > 0.
    mode : {"pingpong", "loop"}
        Walk back along the waypoints at the end ("pingpong"), or return to the start and go
        round again ("loop").
    offset : float
        Distance (m) already walked along the route at time 0 (a phase, e.g. drawn from a seed).
    name : str
        For reasons and plots.
    goal : (x, y), optional
        Where a reactive mover walks to (required for ``"orca"`` and ``"social-force"``, not
        allowed for ``"route"``); it stays there once arrived.
    policy : {"route", "orca", "social-force"}
        ``"route"``: the waypoints in closed form (default); ``"orca"``: optimal reciprocal
        collision avoidance (van den Berg et al. 2011, CrowdNav's humans); ``"social-force"``:
        Helbing and Molnár (1995).
    sees_robot : bool
        A reactive mover avoids the robot too (the robot as a disc at its current velocity);
        False: the robot is invisible to it (CrowdNav's standard setting).

    Examples
    --------
    >>> import aahp
    >>> m = aahp.Mover(aahp.Circle(-4, 0, 0.3), goal=(4, 0), policy="orca", speed=1.0)
    >>> m.reactive, m.center_at(3.0)
    (True, (-4.0, 0.0))
    """

    shape: Obstacle
    waypoints: Sequence[tuple[float, float]] = ()
    speed: float = 1.0
    mode: str = "pingpong"
    offset: float = 0.0
    name: str = "mover"
    goal: tuple[float, float] | None = None
    policy: str = "route"
    sees_robot: bool = False
    _route: tuple[tuple[float, float], ...] = field(init=False, repr=False, compare=False)
    _cum: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.shape, (Circle, Rect, Polygon)):
            raise _aahp.ScenarioError(f"Mover.shape: expected an aahp.Circle, Rect or Polygon, got {type(self.shape).__name__}")
        try:
            wps = tuple((float(x), float(y)) for x, y in self.waypoints)
        except (TypeError, ValueError, OverflowError):
            raise _aahp.ScenarioError(f"Mover.waypoints: expected a sequence of (x, y) pairs, got {self.waypoints!r}") from None
        if not isinstance(self.policy, str) or self.policy not in POLICIES:
            raise _aahp.ScenarioError(f"Mover.policy: must be one of {POLICIES}, got {self.policy!r}")
        reactive = self.policy != "route"
        if not wps and not reactive:
            raise _aahp.ScenarioError("Mover.waypoints: needs at least one waypoint")
        if not all(math.isfinite(c) for p in wps for c in p):
            raise _aahp.ScenarioError(f"Mover.waypoints: must be finite, got {wps!r}")
        for name in ("speed", "offset"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise _aahp.ScenarioError(f"Mover.{name}: must be a finite number >= 0, got {v!r}")
        if self.mode not in MODES:
            raise _aahp.ScenarioError(f"Mover.mode: must be one of {MODES}, got {self.mode!r}")
        if not isinstance(self.sees_robot, (bool, np.bool_)):
            raise _aahp.ScenarioError(f"Mover.sees_robot: must be a bool, got {self.sees_robot!r}")
        goal = None
        if reactive:
            if not isinstance(self.shape, Circle):
                raise _aahp.ScenarioError(f"Mover.shape: a {self.policy!r} mover is a disc (aahp.Circle), got {type(self.shape).__name__}")
            if self.speed <= 0:
                raise _aahp.ScenarioError(f"Mover.speed: a {self.policy!r} mover's preferred speed must be > 0, got {self.speed!r}")
            if self.offset != 0 or self.mode != "pingpong":
                raise _aahp.ScenarioError("Mover.offset and Mover.mode: only for policy='route'")
            try:
                gx, gy = self.goal  # type: ignore[misc]
                goal = (float(gx), float(gy))
            except (TypeError, ValueError, OverflowError):
                raise _aahp.ScenarioError(f"Mover.goal: a {self.policy!r} mover needs goal=(x, y), got {self.goal!r}") from None
            if not all(math.isfinite(c) for c in goal):
                raise _aahp.ScenarioError(f"Mover.goal: must be finite, got {goal!r}")
        elif self.goal is not None:
            raise _aahp.ScenarioError("Mover.goal: only for a reactive policy ('orca' or 'social-force'); a route mover walks its waypoints")
        elif self.sees_robot:
            raise _aahp.ScenarioError("Mover.sees_robot: only for a reactive policy; a route mover never reacts")
        object.__setattr__(self, "goal", goal)
        object.__setattr__(self, "sees_robot", bool(self.sees_robot))
        object.__setattr__(self, "waypoints", wps)
        object.__setattr__(self, "speed", float(self.speed))
        object.__setattr__(self, "offset", float(self.offset))
        # A reactive mover's closed-form motion is standing at its start (the crowd moves it).
        route = (_center(self.shape),) if reactive else (_center(self.shape), *wps)
        if self.mode == "loop":
            route = (*route, route[0])
        cum = [0.0]
        for a, b in zip(route[:-1], route[1:]):
            cum.append(cum[-1] + math.dist(a, b))
        object.__setattr__(self, "_route", route)
        object.__setattr__(self, "_cum", tuple(cum))

    @property
    def reactive(self) -> bool:
        """Whether the mover reacts (``policy`` other than ``"route"``): its motion comes from a
        simulation, not from :meth:`center_at`."""
        return self.policy != "route"

    @property
    def bounding_radius(self) -> float:
        """Radius (m) of the smallest disc about the shape's centre that holds the shape (the
        disc the planner is given for it)."""
        shape, c = self.shape, self._route[0]
        if isinstance(shape, Circle):
            return float(shape.r)
        if isinstance(shape, Rect):
            return 0.5 * math.hypot(shape.width, shape.height)
        return max(math.dist(p, c) for p in shape.points)

    @property
    def length(self) -> float:
        """Length of the route (m): start to last waypoint, or the closed loop."""
        return self._cum[-1]

    def _s(self, t: float) -> float:
        """Arc length along the route (in [0, length]) at time ``t``."""
        L = self.length
        if L <= 0.0:
            return 0.0
        s = self.offset + self.speed * t
        if self.mode == "loop":
            return math.fmod(s, L)
        s = math.fmod(s, 2 * L)
        return 2 * L - s if s > L else s

    def _point(self, s: float) -> tuple[float, float]:
        k = min(max(bisect.bisect_right(self._cum, s) - 1, 0), len(self._route) - 2)
        a, b = self._route[k], self._route[k + 1]
        seg = self._cum[k + 1] - self._cum[k]
        u = 0.0 if seg <= 0 else (s - self._cum[k]) / seg
        return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))

    def center_at(self, t: float) -> tuple[float, float]:
        """Position of the shape's centre at time ``t`` (s)."""
        return self._point(self._s(t))

    def shape_at(self, t: float) -> Obstacle:
        """The shape where it stands at time ``t``."""
        c0 = self._route[0]
        c = self.center_at(t)
        return translate(self.shape, c[0] - c0[0], c[1] - c0[1])

    def knots(self, t0: float, t1: float) -> list[float]:
        """Times in ``[t0, t1]`` between which the mover moves in a straight line: ``t0``, the
        times it passes a waypoint or turns, ``t1``."""
        out = [t0]
        L = self.length
        if self.speed > 0 and L > 0 and t1 > t0 and not self.reactive:
            # Route vertices in "unfolded" arc length: every cum value in every period.
            period = L if self.mode == "loop" else 2 * L
            marks = list(self._cum) if self.mode == "loop" else [*self._cum, *(2 * L - c for c in self._cum)]
            s0, s1 = self.offset + self.speed * t0, self.offset + self.speed * t1
            k = math.floor(s0 / period)
            while k * period <= s1:
                for m in marks:
                    s = k * period + m
                    if s0 < s < s1:
                        out.append(t0 + (s - s0) / self.speed)
                k += 1
            out.sort()
        out.append(t1)
        return out

    def distance_at(self, t: float, p: Sequence[float]) -> float:
        """Distance from point ``p`` to the shape at time ``t`` (0 inside)."""
        x, y = float(p[0]), float(p[1])
        return float(_aahp.moving_distance((x, y), (x, y), self.shape_at(t)._flat(), (0.0, 0.0), (0.0, 0.0)))

    def contact(self, a: Sequence[float], b: Sequence[float], r: float, t0: float, t1: float) -> tuple[bool, float]:
        """Whether a disc of radius ``r`` moving from ``a`` (at ``t0``) to ``b`` (at ``t1``) at
        constant velocity meets the mover, and the smallest centre-to-shape distance meanwhile."""
        return swept_contact(self, a, b, r, t0, t1)


def swept_contact(m: Any, a: Sequence[float], b: Sequence[float], r: float, t0: float, t1: float) -> tuple[bool, float]:
    """:meth:`Mover.contact` for anything with ``knots``, ``center_at`` and ``shape_at`` (a
    mover, or a reactive mover's recorded track): exact for a motion that is linear between
    knots."""
    ts = m.knots(t0, t1)
    dt = t1 - t0
    ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])

    def robot(t: float) -> tuple[float, float]:
        u = 0.0 if dt <= 0 else (t - t0) / dt
        return (ax + u * (bx - ax), ay + u * (by - ay))

    best = math.inf
    for u0, u1 in zip(ts[:-1], ts[1:]):
        c0, c1 = m.center_at(u0), m.center_at(u1)
        shape = m.shape_at(u0)._flat()
        d = _aahp.moving_distance(robot(u0), robot(u1), shape, (0.0, 0.0), (c1[0] - c0[0], c1[1] - c0[1]))
        best = min(best, float(d))
    return best <= r, best


def movers_from_dicts(items: Sequence[dict[str, Any]], source: str = "<dict>") -> tuple[Mover, ...]:
    """Movers from the TOML form ``{circle = [x, y, r] | rect = [...] | polygon = [...],
    waypoints = [[x, y], ...], speed = v, mode = "pingpong", offset = 0.0}``."""
    out = []
    for i, d in enumerate(items):
        if not isinstance(d, dict):
            raise _aahp.ScenarioError(f"{source}: movers[{i}]: expected a table")
        kinds = [k for k in ("circle", "rect", "polygon") if k in d]
        if len(kinds) != 1:
            raise _aahp.ScenarioError(f"{source}: movers[{i}]: needs exactly one of circle, rect, polygon")
        known = {"circle", "rect", "polygon", "waypoints", "speed", "mode", "offset", "name", "goal", "policy", "sees_robot"}
        bad = set(d) - known
        if bad:
            raise _aahp.ScenarioError(f"{source}: movers[{i}]: unknown key(s) {sorted(bad)}; known: {sorted(known)}")
        try:
            k = kinds[0]
            shape: Obstacle = Circle(*d[k]) if k == "circle" else Rect(*d[k]) if k == "rect" else Polygon(d[k])
            out.append(
                Mover(
                    shape,
                    waypoints=d.get("waypoints", []),
                    speed=d.get("speed", 1.0 if d.get("policy", "route") != "route" else 0.0),
                    mode=d.get("mode", "pingpong"),
                    offset=d.get("offset", 0.0),
                    name=d.get("name", f"mover {i}"),
                    goal=d.get("goal"),
                    policy=d.get("policy", "route"),
                    sees_robot=d.get("sees_robot", False),
                )
            )
        except (TypeError, _aahp.AahpError) as e:
            raise _aahp.ScenarioError(f"{source}: movers[{i}]: {e}") from None
    return tuple(out)


__all__ = ["MODES", "POLICIES", "Mover", "movers_from_dicts", "swept_contact", "translate"]
