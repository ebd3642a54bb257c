"""People who react, in an episode: the crowd of a scenario's reactive movers stepped as the
simulation's time advances, their recorded tracks, and the crowd metrics of an episode.

A reactive mover (``aahp.Mover(..., policy="orca" | "social-force")``) has no closed-form
motion: :class:`CrowdStepper` holds the core's ``Crowd`` (``aahp-core``'s ``crowd``) for one
episode, and the loop calls :meth:`CrowdStepper.advance` with the robot's move before it checks
the move. The crowd is stepped in sub-steps of at most ``time_step`` (0.25 s, CrowdNav's), each
a straight line at constant velocity, and every reactive mover's trajectory is recorded as the
piecewise-linear :class:`Track` that the rest of the loop asks instead of the mover: where it
is (the scene, the scan, the tracker), its swept contact with the robot (exact: linear between
knots) and, past the recorded time, where it will be at its current velocity (what world
sensing predicts; a reactive mover's future is not known).

An agent that ``sees_robot`` avoids the robot as a disc at the robot's current velocity: at the
start of a move, the velocity of the move before (every agent decides from the state at the
start of a step, as CrowdNav updates robot and humans simultaneously); within a move that spans
several sub-steps, the move's. The robot does not react inside the crowd's model.

>>> import aahp
>>> w = aahp.World(size=(12.0, 12.0))
>>> m = aahp.Mover(aahp.Circle(2, 6, 0.3), goal=(10, 6), policy="orca")
>>> sc = aahp.Scenario(w, (6, 1, 1.57), (6, 11), robot_radius=0.3, movers=[m])
>>> crowd = CrowdStepper(sc)
>>> crowd.advance((6, 1), (6, 1), 0.0, 1.0, 0.3)
>>> [round(c, 2) for c in crowd.movers[0].center_at(1.0)]
[3.0, 6.0]
"""

from __future__ import annotations

import bisect
import math
from typing import Any, Sequence

import numpy as np

from aahp import _aahp
from aahp.worlds.dynamic import Mover, swept_contact
from aahp.worlds.world import Circle


def _growth(scenario: Any) -> float:
    """The constant growth (m/s) of a reactive mover's disc: ``track_growth``, or the core's
    default where the tracker grows its discs from their covariance (``None``)."""
    g = scenario.track_growth
    if g is None:
        g = _aahp.Perception.defaults()["growth"]
    return float(g) if g is not None else 0.0


#: The crowd's longest sub-step (s): CrowdNav's time step.
TIME_STEP = 0.25

#: A human closer than this (m) to the robot's disc is "discomfort" (CrowdNav's
#: ``discomfort_dist``).
DISCOMFORT_DISTANCE = 0.2


class Track:
    """A reactive mover's motion in one episode, recorded as it is simulated.

    It answers what :class:`aahp.Mover` answers (``center_at``, ``shape_at``, ``knots``,
    ``contact``, ``distance_at``, ``bounding_radius``, ``name``): exactly at recorded times,
    linearly between them, and beyond the last one at the current velocity.
    """

    #: As :attr:`aahp.Mover.reactive`.
    reactive = True

    def __init__(self, mover: Mover) -> None:
        self.mover = mover
        self.name = mover.name
        assert isinstance(mover.shape, Circle)
        self.radius = float(mover.shape.r)
        self.bounding_radius = self.radius
        self.times: list[float] = [0.0]
        self.centers: list[tuple[float, float]] = [(float(mover.shape.cx), float(mover.shape.cy))]
        self.velocity = (0.0, 0.0)
        self.stepper: CrowdStepper | None = None  # the crowd it belongs to

    def history(self, t: float) -> np.ndarray:
        """The recorded track up to ``t``, ``(K, 3)``: time, x, y (what has been seen of it)."""
        k = bisect.bisect_right(self.times, t + 1e-9)
        return np.column_stack([self.times[:k], np.asarray(self.centers[:k]).reshape(-1, 2)])

    def predictor(self, scenario: Any, dt: float) -> Any:
        """The crowd's ORCA rollout predictor (``aahp._aahp.CrowdPredictor``) for decisions of
        ``dt`` s and ``scenario.dwell`` (built once per episode)."""
        assert self.stepper is not None
        return self.stepper.predictor(scenario, dt)

    def _record(self, t: float, c: tuple[float, float], v: tuple[float, float]) -> None:
        self.times.append(t)
        self.centers.append(c)
        self.velocity = v

    def _truncate(self, n: int, v: tuple[float, float]) -> None:
        del self.times[n:], self.centers[n:]
        self.velocity = v

    def center_at(self, t: float) -> tuple[float, float]:
        """Centre at time ``t`` (s)."""
        ts = self.times
        if t >= ts[-1]:
            c = self.centers[-1]
            dt = t - ts[-1]
            return (c[0] + self.velocity[0] * dt, c[1] + self.velocity[1] * dt)
        k = max(bisect.bisect_right(ts, t) - 1, 0)
        a, b = self.centers[k], self.centers[k + 1]
        u = (t - ts[k]) / (ts[k + 1] - ts[k])
        return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))

    def shape_at(self, t: float) -> Circle:
        """The disc at time ``t``."""
        c = self.center_at(t)
        return Circle(c[0], c[1], self.radius)

    def knots(self, t0: float, t1: float) -> list[float]:
        """``t0``, the recorded times strictly between, ``t1``."""
        i, j = bisect.bisect_right(self.times, t0), bisect.bisect_left(self.times, t1)
        return [t0, *self.times[i:j], t1]

    def contact(self, a: Sequence[float], b: Sequence[float], r: float, t0: float, t1: float) -> tuple[bool, float]:
        """As :meth:`aahp.Mover.contact`."""
        return swept_contact(self, a, b, r, t0, t1)

    def distance_at(self, t: float, p: Sequence[float]) -> float:
        """Distance from ``p`` to the disc at time ``t`` (0 inside)."""
        c = self.center_at(t)
        return max(math.dist(c, (float(p[0]), float(p[1]))) - self.radius, 0.0)

    def path(self) -> np.ndarray:
        """The recorded track, ``(K, 3)``: time, x, y."""
        return np.column_stack([self.times, np.asarray(self.centers).reshape(-1, 2)])


class CrowdStepper:
    """The reactive movers of one episode of ``scenario`` (nothing to do without any).

    ``movers`` are the scenario's movers in order, each reactive one replaced by its
    :class:`Track`: the loop asks them, not ``scenario.movers``.
    """

    def __init__(self, scenario: Any, time_step: float = TIME_STEP) -> None:
        self.scenario = scenario
        self.time_step = float(time_step)
        self.tracks = [Track(m) for m in scenario.movers if m.reactive]
        for tr in self.tracks:
            tr.stepper = self
        self._predictor: tuple[float, Any] | None = None
        it = iter(self.tracks)
        self.movers: list[Any] = [next(it) if m.reactive else m for m in scenario.movers]
        self.t = 0.0
        self._core = None
        self._robot_v = (0.0, 0.0)  # the robot's velocity at the crowd's time
        self._undo: tuple[float, Any, list[int], list[tuple[float, float]], tuple[float, float]] | None = None
        if self.tracks:
            specs = []
            for t in self.tracks:
                m = t.mover
                assert m.goal is not None
                specs.append((t.centers[0][0], t.centers[0][1], m.goal[0], m.goal[1], t.radius, m.speed, m.policy,
                              m.sees_robot, [(float(x), float(y)) for x, y in m.waypoints]))
            self._core = _aahp.Crowd(scenario._world_core(), specs, self.time_step)

    def predictor(self, scenario: Any, dt: float) -> Any:
        """The ORCA rollout predictor of this crowd for decisions of ``dt`` s: over ``dt +
        scenario.dwell``, the current-velocity discs growing at ``track_growth``."""
        if self._predictor is None or self._predictor[0] != dt:
            self._predictor = (dt, _aahp.CrowdPredictor(scenario._world_core(), dt + scenario.dwell, self.time_step,
                                                        current_growth=_growth(scenario)))
        return self._predictor[1]

    def advance(self, a: Sequence[float], b: Sequence[float], t0: float, t1: float, radius: float) -> None:
        """Step the crowd over ``[t0, t1]`` while the robot (a disc of ``radius``) moves from
        ``a`` to ``b`` at constant velocity. A call that starts before the crowd's time (the
        loop tried a move and took another) first goes back to ``t0``, which must be where the
        previous call started."""
        core = self._core
        if core is None or t1 <= t0:
            return
        if t0 < self.t - 1e-9:
            if self._undo is None or abs(self._undo[0] - t0) > 1e-9:
                raise _aahp.InvalidValueError(f"crowd: cannot go back from {self.t} s to {t0} s")
            self.t, core, lengths, vels, self._robot_v = self._undo
            for tr, n, v in zip(self.tracks, lengths, vels):
                tr._truncate(n, v)
            self._core = core
        self._undo = (self.t, core.copy(), [len(tr.times) for tr in self.tracks], [tr.velocity for tr in self.tracks],
                      self._robot_v)
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        dt = t1 - t0
        v = ((bx - ax) / dt, (by - ay) / dt)
        n = max(1, math.ceil(dt / self.time_step - 1e-9))
        h = dt / n
        for k in range(n):
            u = k / n
            seen = self._robot_v if k == 0 else v
            core.step(h, (ax + u * (bx - ax), ay + u * (by - ay), seen[0], seen[1], float(radius)))
            t = t0 + (k + 1) * h if k + 1 < n else t1
            pos, vel = core.positions(), core.velocities()
            for i, tr in enumerate(self.tracks):
                tr._record(t, (float(pos[i, 0]), float(pos[i, 1])), (float(vel[i, 0]), float(vel[i, 1])))
        self.t = t1
        self._robot_v = v

    def paths(self, t_end: float) -> list[np.ndarray]:
        """Every mover's track over ``[0, t_end]``, ``(K, 3)`` (time, x, y) each: a reactive
        mover's record, a route mover's centre at its knots."""
        out = []
        for m in self.movers:
            if isinstance(m, Track):
                p = m.path()
                out.append(p[p[:, 0] <= t_end + 1e-9])
            else:
                ts = m.knots(0.0, t_end) if t_end > 0 else [0.0]
                out.append(np.array([(t, *m.center_at(t)) for t in ts], dtype=np.float64).reshape(-1, 3))
        return out


def _interp(track: np.ndarray, ts: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(ts, track[:, 0], track[:, 1]), np.interp(ts, track[:, 0], track[:, 2])])


def crowd_metrics(
    path: np.ndarray, times: np.ndarray, mover_paths: Sequence[np.ndarray], mover_radii: Sequence[float], radius: float
) -> tuple[float, float]:
    """``(discomfort, min_separation)`` of an episode, exactly for piecewise-linear motions.

    ``discomfort`` is the fraction of the episode's time during which some mover's disc is
    within :data:`DISCOMFORT_DISTANCE` of the robot's disc; ``min_separation`` the smallest gap
    (m) between the robot's disc and any mover's (negative: overlap; ``inf`` without movers).
    The robot moves linearly between ``path[k]`` at ``times[k]``; each mover linearly between
    the rows (time, x, y) of its path.
    """
    times = np.asarray(times, dtype=np.float64)
    T = float(times[-1]) if len(times) else 0.0
    if not len(mover_paths) or T <= 0:
        return 0.0, math.inf
    best = math.inf
    spans: list[tuple[float, float]] = []
    for track, rm in zip(mover_paths, mover_radii):
        ts = np.unique(np.concatenate([times, track[:, 0][(track[:, 0] > 0) & (track[:, 0] < T)]]))
        d = _interp(track, ts) - np.column_stack([np.interp(ts, times, path[:, 0]), np.interp(ts, times, path[:, 1])])
        reach = radius + rm
        for k in range(len(ts) - 1):
            p, e = d[k], d[k + 1] - d[k]
            ee = float(e @ e)
            s = 0.0 if ee <= 0 else min(max(-float(p @ e) / ee, 0.0), 1.0)
            best = min(best, float(np.hypot(*(p + s * e))) - reach)
            # |p + s e|^2 < R^2 for s in (s0, s1): the part of the interval in discomfort.
            R = reach + DISCOMFORT_DISTANCE
            c = float(p @ p) - R * R
            if ee <= 0:
                if c < 0:
                    spans.append((ts[k], ts[k + 1]))
                continue
            bq = float(p @ e)
            disc = bq * bq - ee * c
            if disc <= 0:
                continue
            r0, r1 = (-bq - math.sqrt(disc)) / ee, (-bq + math.sqrt(disc)) / ee
            lo, hi = max(r0, 0.0), min(r1, 1.0)
            if hi > lo:
                w = ts[k + 1] - ts[k]
                spans.append((ts[k] + lo * w, ts[k] + hi * w))
    total, end = 0.0, -math.inf
    for lo, hi in sorted(spans):
        if hi <= end:
            continue
        total += hi - max(lo, end)
        end = hi
    return total / T, best


__all__ = ["DISCOMFORT_DISTANCE", "TIME_STEP", "CrowdStepper", "Track", "crowd_metrics", "orca_prediction"]



def orca_prediction(scenario: Any, t: float, dt: float, movers: Sequence[Any], rows: np.ndarray) -> np.ndarray:
    """World sensing with ``predict="orca"``: ``rows`` (:func:`aahp.tracking.exact_discs`, one per
    mover) with each reactive mover's disc replaced by the one ORCA run forward on the observed
    crowd predicts (``aahp-core``'s ``crowd::predict``), and each reactive mover's disc at its
    current velocity appended (growing at ``track_growth``). What is observed of a human is what
    world sensing gives (its position, velocity and radius) and its track so far, from which
    ``crowd::intent`` reads the heading of its goal and its preferred speed; its true goal is not
    used."""
    idx = [i for i, m in enumerate(movers) if isinstance(m, Track)]
    if not idx:
        return rows
    tracks = [movers[i] for i in idx]
    predictor = tracks[0].predictor(scenario, dt)
    humans = []
    for i, tr in zip(idx, tracks):
        gx, gy, speed, standing = predictor.intent(tr.history(t))
        humans.append((*rows[i, :5], gx, gy, speed, float(standing)))
    discs = predictor.predict(np.asarray(humans, dtype=np.float64))
    out = np.array(rows, dtype=np.float64, copy=True)
    out[idx] = discs[: len(idx)]
    return np.vstack([out, discs[len(idx):]])
