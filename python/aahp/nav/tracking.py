"""Moving obstacles as the robot can know them: from its own scans (tracking) or, in the
simulator's exact world, from the movers themselves.

Both give the planner a list of moving discs ``(cx, cy, vx, vy, radius[, growth])`` that the
core checks in space and time over one step (``aahp-core``'s ``planner::WithMovers``): a
candidate whose move would meet a disc moving at its velocity (its radius growing at ``growth``
m/s over the prediction) is infeasible, and eq. 15/18 see the discs where they will be at the
end of the step. :func:`wall_images` adds the mirror image of a disc whose course runs into a
mapped wall (a mover turns there; it does not walk through).

The scan tracker (:class:`ScanTracker`) is the core's ``nav::Perception`` (plain ``f64``
arithmetic in a fixed order: the same numbers on every machine of one kind, unlike numpy's
CPU-dispatched kernels; issue 15). It knows nothing but the scans and the map the robot was
given: hits that the map does not explain are clustered along the scan, fitted with circles and
tracked by constant-velocity Kalman filters, fed by every scan of the lidar (``scan_rate``), not
only the scans of decisions. Only tracks whose velocity is significant against their own
covariance become moving discs (issue 16: the robot's view of static unmapped poles is not a
crowd); see ``docs/dynamic.md``, "Static or moving".

>>> import aahp, numpy as np
>>> w = aahp.World(size=(20, 20))
>>> sc = aahp.Scenario(w, (2, 10, 0), (18, 10), robot_radius=0.3, sensor_range=5.0)
>>> t = ScanTracker(sc, fov=np.pi, n_rays=181)
>>> for k in range(8):  # a 0.4 m disc 3 m ahead moving up at 1 m/s, scanned at 10 Hz
...     seen = aahp.World(size=(20, 20), obstacles=[aahp.Circle(5, 10 + 0.1 * k, 0.4)])
...     discs = t.update((2, 10, 0), seen.scan((2, 10, 0), np.pi, 181, 5.0), np.pi, 0.1 * k)
>>> len(discs), round(float(discs[0, 1]), 1), round(float(discs[0, 3]), 1), round(float(discs[0, 4]), 2)
(1, 10.7, 1.0, 0.55)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aahp import _aahp
from aahp.worlds.crowd import _growth


def exact_discs(scenario: Any, t: float, dt: float, movers: Any = None, rollout: bool = True) -> np.ndarray:
    """The scenario's movers (or ``movers``, the episode's: reactive ones as their simulated
    tracks, which continue at their current velocity past the present) as discs moving over
    ``[t, t + dt]`` (world sensing). With ``predict="orca"`` and ``rollout`` (the default) the
    reactive movers' discs are ORCA's prediction run forward, plus their discs at the current
    velocity (:func:`aahp.worlds.crowd.orca_prediction`); ``rollout=False`` gives one disc per
    mover as it moves now (what ORCA as the robot's policy takes)."""
    ms = list(scenario.movers if movers is None else movers)
    # A reactive mover may change course (it gives way to others): its disc grows at
    # ``track_growth`` m/s over the prediction, as a tracked one's; a route is known exactly.
    reactive = [bool(getattr(m, "reactive", False)) for m in ms]
    out = []
    for m, r in zip(ms, reactive):
        c0, c1 = m.center_at(t), m.center_at(t + dt)
        v = ((c1[0] - c0[0]) / dt, (c1[1] - c0[1]) / dt) if dt > 0 else (0.0, 0.0)
        row = (c0[0], c0[1], v[0], v[1], m.bounding_radius)
        out.append((*row, _growth(scenario) if r else 0.0) if any(reactive) else row)
    rows = np.asarray(out, dtype=np.float64).reshape(-1, 6 if any(reactive) else 5)
    if rollout and scenario.predict == "orca" and any(reactive):
        from aahp.worlds.crowd import orca_prediction  # people predicted by ORCA run forward

        return orca_prediction(scenario, t, dt, ms, rows)
    return rows


def _pose(pose: Any) -> tuple[float, float, float]:
    return (float(pose[0]), float(pose[1]), float(pose[2]))


#: "Not given": the core's default applies.
_CORE_DEFAULT: Any = object()


def scan_tolerance(scenario: Any) -> float:
    """How far (m) from every mapped obstacle a scan hit must lie to be unexplained (tracking):
    three quarters of an A* cell, at least twice the scan margin."""
    return max(0.75 * scenario.astar_grid[0], 2 * scenario.margin, 1e-6)


class ScanTracker:
    """Tracks the scan clusters the map does not explain (scan sensing): a thin wrapper of the
    core's ``nav::Perception``.

    Every scan (:meth:`observe`; the simulator feeds it at ``scan_rate`` while the robot moves,
    not only at decisions) is cut into clusters of unexplained hits; hits in cells hit in every
    scan for ``settle`` s are static (a box the map does not know, a worker who stopped) and not
    tracked; clusters are fitted with circles and tracked by constant-velocity Kalman filters.
    :meth:`update` returns the *moving* tracks as discs ``(cx, cy, vx, vy, radius + pad,
    growth)``: a track is moving when its velocity is significant against its own covariance
    (chi-square above ``moving_chi2``, 2 dof) and its displacement since it started is too, at
    least ``min_speed``. A static cluster gives no disc: it is an obstacle in the scan already.
    A track too young to tell (fewer than ``min_hits`` scans since it started or re-learnt its
    velocity) is unknown and gives a disc too: it may be a walker just seen. The disc's growth
    over the prediction is the constant ``growth`` (m/s), or with ``growth=None``
    ``growth_sigma`` standard deviations of the track's velocity.

    Parameters
    ----------
    scenario : Scenario
        The map the robot was given (``scenario.world``) and its lidar (``scenario.lidar``,
        ``sensor_range``).
    growth : float or None, optional
        Constant growth (m/s) of every disc (the core's default: 0.4); ``None``: from each
        track's covariance (``growth_sigma`` velocity deviations, at most ``max_growth``).
    fov, n_rays : optional
        The scans' field of view and ray count (default: ``scenario.lidar``).
    **params : float
        Any other parameter of the core's tracker by name (``link``, ``pad``, ``accel``,
        ``noise``, ``moving_chi2``, ``min_speed``, ``settle``, ...; :meth:`defaults`).
    """

    def __init__(self, scenario: Any, growth: Any = _CORE_DEFAULT, *, fov: float | None = None,
                 n_rays: int | None = None, **params: float) -> None:
        lf, lr = scenario.lidar
        self.fov = float(lf if fov is None else fov)
        self.n_rays = int(lr if n_rays is None else n_rays)
        inc = self.fov / (self.n_rays - 1) if self.n_rays > 1 else 0.0
        kw = {"tolerance": scan_tolerance(scenario), **{k: float(v) for k, v in params.items()}}
        if growth is not _CORE_DEFAULT:
            kw["growth"] = math.nan if growth is None else float(growth)
        self._core = _aahp.Perception(scenario._world_core(), -0.5 * self.fov, inc, self.n_rays,
                                      float(scenario.sensor_range), kw)

    @staticmethod
    def defaults() -> dict[str, float | None]:
        """The core's default parameters (``growth`` ``None``: from the covariance)."""
        return dict(_aahp.Perception.defaults())

    @property
    def params(self) -> dict[str, float | None]:
        """The parameters in effect."""
        return dict(self._core.params)

    def __getattr__(self, name: str) -> Any:
        # The parameters read as attributes (``tracker.pad``), as before.
        if name.startswith("_"):
            raise AttributeError(name)
        params = self._core.params
        if name in params:
            return params[name]
        raise AttributeError(name)

    def _check(self, fov: float) -> None:
        if not math.isclose(float(fov), self.fov, rel_tol=0.0, abs_tol=1e-12):
            raise _aahp.ShapeError(f"fov {fov} differs from the tracker's lidar ({self.fov})")

    def observe(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> None:
        """Take one scan at time ``t`` (s) from ``pose``."""
        self._check(fov)
        self._core.observe(_pose(pose), np.ascontiguousarray(ranges, dtype=np.float64), float(t))

    def update(self, pose: tuple[float, float, float], ranges: np.ndarray, fov: float, t: float) -> np.ndarray:
        """Take the scan of a decision and return the moving tracks as discs ``(k, 6)``."""
        self._check(fov)
        return self._core.update(_pose(pose), np.ascontiguousarray(ranges, dtype=np.float64), float(t))

    def tracks(self) -> np.ndarray:
        """Every track ``(k, 10)``: ``cx, cy, vx, vy, radius, sigma_v, velocity_chi2,
        displacement_chi2, moving, static`` (the last two 1.0 or 0.0; neither: still unknown)."""
        return self._core.tracks()


def wall_images(world: Any, discs: np.ndarray, horizon: float, min_cos: float = 0.2) -> np.ndarray:
    """The discs plus, for each one whose straight course meets a mapped obstacle within
    ``horizon`` s, its mirror image in that obstacle's surface (moved back by its radius): a
    mover cannot walk through a wall, and the image is where it would be were it to turn back
    there. Grazing courses (cosine of incidence below ``min_cos``) get no image. The surface
    normal is the gradient of the map's clearance just before the hit (the core's
    ``nav::wall_images``). Returns ``(m, 6)`` (a 5-column input gets growth 0)."""
    d = np.ascontiguousarray(discs, dtype=np.float64)
    return _aahp.wall_images(world._core, d, float(horizon), float(min_cos))


__all__ = ["ScanTracker", "exact_discs", "scan_tolerance", "wall_images"]
