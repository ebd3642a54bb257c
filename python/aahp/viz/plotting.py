"""Figures like the paper's (matplotlib, an optional extra: ``pip install "aahp[plot]"``).

- :func:`plot_paths`: every method's path on a scenario (Figs. 8-17);
- :func:`plot_weight_sets`: the full and reduced weight sets in weight space (Figs. 4-5);
- :func:`plot_decision`: one decision step (Figs. 6-7): sensing boundary, candidates, the A*
  reference point, the local winners and the choice;
- :func:`animate`: an animated GIF of an episode (Pillow), movers drawn where they are at each frame;
- :func:`plot_dynamic_run`: one episode in a changing world, the robot and the movers at a few
  moments of the same time scale.

Obstacles the map does not know (``Scenario.unknown``) are drawn with a dashed outline and no fill
("not on the map"); moving obstacles (``Scenario.movers``) in orange, their routes faint.

Plotting reads results; it never runs the simulation itself.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np

from aahp.nav.ahp import full_weight_set, reduced_weight_set

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from aahp.worlds.scenario import Scenario
    from aahp.sim import Decision, Result

_COLORS = {
    "AHP with W_obj1": "tab:green",
    "AHP with W_obj2": "tab:olive",
    "AHP with W_obj3": "tab:cyan",
    "APF": "tab:gray",
    "A* Path": "black",
    "APF with A*": "tab:purple",
    "AAHP without A*": "tab:orange",
    "AAHP": "tab:red",
}


def _plt() -> Any:
    try:
        import matplotlib

        if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
            import os

            if not os.environ.get("DISPLAY"):
                matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised only without the extra
        raise ImportError('plotting needs matplotlib: pip install "aahp[plot]"') from e
    return plt


def draw_world(ax: Axes, scenario: Scenario) -> None:
    """Draw the map border, obstacles, start and goal on ``ax``."""
    from matplotlib.patches import Circle as MCircle
    from matplotlib.patches import Polygon as MPolygon
    from matplotlib.patches import Rectangle

    from aahp.worlds.world import Circle, Polygon, Rect

    world = scenario.world
    (ox, oy), (w, h) = world.origin, world.size
    ax.add_patch(Rectangle((ox, oy), w, h, fill=False, lw=1.5, ec="black"))
    grid = world.grid
    if grid is not None:
        occ, res, origin = grid.occupied, grid.resolution, grid.origin
        ax.imshow(
            np.asarray(occ, dtype=float),
            origin="lower",
            cmap="Greys",
            vmin=0,
            vmax=1,
            extent=(origin[0], origin[0] + occ.shape[1] * res, origin[1], origin[1] + occ.shape[0] * res),
        )
    for ob in world.obstacles:
        if isinstance(ob, Rect):
            ax.add_patch(Rectangle((ob.x0, ob.y0), ob.x1 - ob.x0, ob.y1 - ob.y0, fc="0.35", ec="0.2"))
        elif isinstance(ob, Circle):
            ax.add_patch(MCircle((ob.cx, ob.cy), ob.r, fc="0.35", ec="0.2"))
        elif isinstance(ob, Polygon):
            ax.add_patch(MPolygon(np.asarray(ob.points), closed=True, fc="0.35", ec="0.2"))
    ax.plot(*scenario.start[:2], "bs", ms=8, label="start")
    ax.plot(*scenario.goal, "r*", ms=12, label="goal")
    ax.set_xlim(ox - 1, ox + w + 1)
    ax.set_ylim(oy - 1, oy + h + 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


#: Style of the things the map does not know.
_UNKNOWN = {"fill": False, "ec": "tab:brown", "ls": "--", "lw": 1.4}
_MOVER = {"fc": "tab:orange", "ec": "tab:red", "alpha": 0.8, "lw": 1.0}


def _patch(shape: Any, **style: Any) -> Any:
    """A matplotlib patch of an ``aahp`` shape."""
    from matplotlib.patches import Circle as MCircle
    from matplotlib.patches import Polygon as MPolygon
    from matplotlib.patches import Rectangle

    from aahp.worlds.world import Circle, Rect

    if isinstance(shape, Rect):
        return Rectangle((shape.x0, shape.y0), shape.x1 - shape.x0, shape.y1 - shape.y0, **style)
    if isinstance(shape, Circle):
        return MCircle((shape.cx, shape.cy), shape.r, **style)
    return MPolygon(np.asarray(shape.points), closed=True, **style)


def draw_unknown(ax: Axes, scenario: Scenario) -> list[Any]:
    """Draw the obstacles that are not on the map (``scenario.unknown``): dashed outlines, no
    fill, labelled "not on the map". Returns the patches.
    """
    out = []
    for i, ob in enumerate(scenario.unknown):
        patch = _patch(ob, label="not on the map" if i == 0 else None, zorder=2, **_UNKNOWN)
        ax.add_patch(patch)
        out.append(patch)
    return out


def draw_mover_routes(ax: Axes, scenario: Scenario) -> None:
    """Draw every mover's route (its centre's polyline, closed for ``"loop"``), faint, with its
    start position outlined.
    """
    for i, m in enumerate(scenario.movers):
        route = np.asarray(m._route)
        ax.plot(route[:, 0], route[:, 1], "-", color="tab:orange", alpha=0.35, lw=1.0, zorder=1,
                label="movers' routes" if i == 0 else None)
        ax.add_patch(_patch(m.shape_at(0.0), fill=False, ec="tab:orange", alpha=0.5, lw=0.8, ls=":", zorder=1))


def mover_patches(ax: Axes, scenario: Scenario, t: float = 0.0) -> list[Any]:
    """Add one patch per mover, drawn where it stands at time ``t`` (s); move them with
    :func:`move_movers`.
    """
    out = []
    for i, m in enumerate(scenario.movers):
        patch = _patch(m.shape_at(t), zorder=4, label="movers" if i == 0 else None, **_MOVER)
        ax.add_patch(patch)
        out.append(patch)
    return out


def move_movers(patches: list[Any], scenario: Scenario, t: float) -> None:
    """Put each mover's patch where the mover stands at time ``t`` (s) (see :func:`mover_patches`)."""
    from matplotlib.patches import Circle as MCircle
    from matplotlib.patches import Rectangle

    for patch, m in zip(patches, scenario.movers):
        shape = m.shape_at(t)
        if isinstance(patch, MCircle):
            patch.set_center((shape.cx, shape.cy))
        elif isinstance(patch, Rectangle):
            patch.set_xy((shape.x0, shape.y0))
        else:
            patch.set_xy(np.asarray(shape.points))


def pose_times(scenario: Scenario, result: Result) -> np.ndarray:
    """Simulated time (s) of each pose of ``result.path``: one step (or in-place turn) takes
    ``step_length / robot_speed``; the last pose is at ``result.time`` (the final drive onto the
    goal may be shorter).
    """
    n = len(result.path)
    dt = scenario.step / scenario.robot_speed
    t = np.minimum(np.arange(n) * dt, result.time)
    if n:
        t[-1] = result.time
    return t


def plot_paths(scenario: Scenario, results: Mapping[str, Result], ax: Axes | None = None) -> Figure:
    """Every method's path on the scenario's map (like the paper's Figs. 8-17), with the
    obstacles not on the map (dashed) and the movers' routes (faint)."""
    plt = _plt()
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 8))
    else:
        fig = ax.figure
    draw_world(ax, scenario)
    draw_unknown(ax, scenario)
    draw_mover_routes(ax, scenario)
    for name, res in results.items():
        style = "--" if name == "A* Path" else "-"
        label = name if res.success else f"{name} ({res.outcome})"
        ax.plot(res.path[:, 0], res.path[:, 1], style, color=_COLORS.get(name), lw=1.6, label=label)
    ax.set_title(f"{scenario.name}: paths")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    return fig


def plot_weight_sets(cell: float = 0.1) -> Figure:
    """The full 637 and the reduced weight vectors in (W1, W2, W3) space (Figs. 4-5)."""
    plt = _plt()
    full, red = full_weight_set(), reduced_weight_set(cell)
    fig = plt.figure(figsize=(11, 5))
    for k, (w, title) in enumerate(((full, f"full set ({len(full)})"), (red, f"reduced set, cell {cell} ({len(red)})"))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.scatter(w[:, 0], w[:, 1], w[:, 2], s=8 if k == 0 else 22, c=w[:, 2], cmap="viridis")
        ax.set_xlabel("W1 (distance)")
        ax.set_ylabel("W2 (rotation)")
        ax.set_zlabel("W3 (safety)")
        ax.set_title(title)
        ax.view_init(elev=25, azim=45)
    return fig


def plot_decision(scenario: Scenario, decision: Decision, result: Result | None = None, ax: Axes | None = None) -> Figure:
    """One decision step (like Figs. 6-7): sensing boundary, candidates, the reference point,
    the local winners and the choice, zoomed on the robot."""
    plt = _plt()
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 7))
    else:
        fig = ax.figure
    draw_world(ax, scenario)
    x, y, th = decision.pose
    R = scenario.sensor_range
    if result is not None:
        ax.plot(result.path[:, 0], result.path[:, 1], "-", color="0.6", lw=1, label="path")
        if result.reference_path is not None:
            ref = np.asarray(result.reference_path)
            ax.plot(ref[:, 0], ref[:, 1], "--", color="black", lw=1, label="A* path")
    a = np.linspace(th - scenario.fov / 2, th + scenario.fov / 2, 100)
    ax.plot(x + R * np.cos(a), y + R * np.sin(a), "b:", lw=1, label="sensing boundary")
    c, f = decision.candidates, decision.feasible.astype(bool)
    ax.plot(c[f, 0], c[f, 1], "o", mfc="white", mec="tab:blue", ms=4, zorder=3, label="feasible candidates")
    if (~f).any():
        ax.plot(c[~f, 0], c[~f, 1], "x", color="tab:gray", ms=4, zorder=3, label="infeasible")
    w = np.asarray(decision.local_winners, dtype=int)
    if w.size:
        ax.plot(c[w, 0], c[w, 1], "o", color="tab:orange", ms=10, alpha=0.8, zorder=4, label=f"local winners ({w.size})")
    if decision.choice >= 0:
        ax.plot(*c[decision.choice], "*", color="tab:red", ms=16, zorder=5, label="choice")
    if decision.reference is not None:
        ax.plot(*decision.reference, "kD", ms=5, zorder=6, label="reference point")
    ax.plot(x, y, "o", color="tab:blue", ms=4)
    ax.add_patch(plt.Circle((x, y), scenario.robot_radius, fill=False, ec="tab:blue"))
    ax.set_xlim(x - 3 * R, x + 3 * R)
    ax.set_ylim(y - 3 * R, y + 3 * R)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    ax.set_title(f"{scenario.name}: one decision step")
    return fig


def animate(scenario: Scenario, result: Result, path: str | Path, every: int = 1, fps: int = 15) -> Path:
    """Write an animated GIF of an episode (Pillow writer) and return its path.

    Each frame shows the path so far and every mover where it stands at that pose's simulated
    time (:func:`pose_times`); obstacles not on the map are dashed, movers' routes faint."""
    plt = _plt()
    from matplotlib.animation import FuncAnimation, PillowWriter

    fig, ax = plt.subplots(figsize=(6, 6))
    draw_world(ax, scenario)
    draw_unknown(ax, scenario)
    draw_mover_routes(ax, scenario)
    if result.reference_path is not None:
        ref = np.asarray(result.reference_path)
        ax.plot(ref[:, 0], ref[:, 1], "--", color="black", lw=0.8)
    (line,) = ax.plot([], [], "-", color=_COLORS.get(result.method, "tab:red"), lw=1.5)
    (dot,) = ax.plot([], [], "o", color="tab:blue", ms=4)
    movers = mover_patches(ax, scenario)
    times = pose_times(scenario, result)
    frames = list(range(0, len(result.path), max(1, every)))
    if frames[-1] != len(result.path) - 1:
        frames.append(len(result.path) - 1)

    def update(k: int) -> tuple[Any, ...]:
        line.set_data(result.path[: k + 1, 0], result.path[: k + 1, 1])
        dot.set_data([result.path[k, 0]], [result.path[k, 1]])
        move_movers(movers, scenario, float(times[k]))
        return (line, dot, *movers)

    ax.set_title(f"{scenario.name}: {result.method} ({result.outcome})")
    anim = FuncAnimation(fig, update, frames=frames, blit=True)
    out = Path(path)
    anim.save(out, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return out


def plot_dynamic_run(scenario: Scenario, result: Result, snapshots: int = 6, ax: Axes | None = None,
                     zoom: float | None = None) -> Figure:
    """One episode in a changing world: the path coloured by time, and the robot and every mover
    at ``snapshots`` moments on the same colour scale (a mover and the robot of one colour were
    there at the same time), over the map, the obstacles not on it (dashed) and the movers' routes.

    ``zoom``: show only the box around the path with this margin (m).
    """
    plt = _plt()
    from matplotlib.collections import LineCollection

    if ax is None:
        fig, ax = plt.subplots(figsize=(9, 6))
    else:
        fig = ax.figure
    draw_world(ax, scenario)
    draw_unknown(ax, scenario)
    draw_mover_routes(ax, scenario)
    times = pose_times(scenario, result)
    t_end = max(float(times[-1]), 1e-9)
    cmap = plt.get_cmap("viridis")
    pts = result.path
    if len(pts) > 1:
        seg = np.stack([pts[:-1], pts[1:]], axis=1)
        lc = LineCollection(list(seg), cmap=cmap, norm=plt.Normalize(0, t_end), lw=2.2, zorder=5)
        lc.set_array(0.5 * (times[:-1] + times[1:]))
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, fraction=0.03, pad=0.02, label="time (s)")
    n = max(1, int(snapshots))
    for j, k in enumerate(np.unique(np.linspace(0, len(pts) - 1, n).round().astype(int))):
        c = cmap(float(times[k]) / t_end)
        ax.add_patch(plt.Circle(tuple(pts[k]), scenario.robot_radius, fc=c, ec="black", lw=0.8, zorder=6,
                                label="robot at snapshot times" if j == 0 else None))
        for i, m in enumerate(scenario.movers):
            ax.add_patch(_patch(m.shape_at(float(times[k])), fc=c, ec="0.2", lw=0.4, alpha=0.85, zorder=4,
                                label="movers at snapshot times" if j == 0 and i == 0 else None))
    if zoom is not None and len(pts):
        (x0, y0), (x1, y1) = pts.min(axis=0) - zoom, pts.max(axis=0) + zoom
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    outcome = result.outcome + (f", {result.collisions} contact(s)" if result.collisions else "")
    ax.set_title(f"{scenario.name}: {result.method} ({outcome}, {result.time:.1f} s, min clearance {result.min_clearance:.2f} m)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.12, 1.0), fontsize=8, borderaxespad=0.0)
    return fig


__all__ = [
    "animate",
    "draw_mover_routes",
    "draw_unknown",
    "draw_world",
    "move_movers",
    "mover_patches",
    "plot_decision",
    "plot_dynamic_run",
    "plot_paths",
    "plot_weight_sets",
    "pose_times",
]


# ---- studies (aahp.sweep) -----------------------------------------------------------------------------


def plot_study(df: Any, title: str | None = None) -> Figure:
    """The distributions of a sweep (``aahp.sweep`` / ``aahp.read_sweep``), per planner.

    Three panels: the ECDF of path length over the A* grid length (reached episodes), the success
    rate per kind and planner, and the mean heading change per step (box plots of the reached
    episodes).
    """
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.2))
    from aahp.studies.claims import planner_order

    planners = planner_order(df)
    kinds = list(dict.fromkeys(df["kind"]))
    ran = df[df["outcome"] != "error"]
    ok = ran[ran["outcome"] == "reached"]
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    color = {p: _COLORS.get(p, cycle[i % len(cycle)]) for i, p in enumerate(planners)}

    ax = axes[0]
    for p in planners:
        g = ok[ok["planner"] == p]
        r = np.sort((g["distance"] / g["astar_length"]).to_numpy(dtype=float))
        r = r[np.isfinite(r)]
        if r.size:
            n_all = int((ran["planner"] == p).sum())
            # Heights out of all episodes: the curve ends at the success rate.
            ax.step(r, np.arange(1, r.size + 1) / n_all, where="post", color=color[p], label=f"{p} (n={r.size})")
    ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xlim(0.85, 2.0)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("path length / A* grid length")
    ax.set_ylabel("share of episodes (reached, at most x)")
    ax.set_title("length over A* (ECDF)")
    ax.legend(fontsize=8, loc="lower right")

    ax = axes[1]
    width = 0.8 / max(len(planners), 1)
    for i, p in enumerate(planners):
        rates = []
        for k in kinds:
            g = ran[(ran["planner"] == p) & (ran["kind"] == k)]
            rates.append(float((g["outcome"] == "reached").mean()) if len(g) else np.nan)
        ax.bar(np.arange(len(kinds)) + (i - (len(planners) - 1) / 2) * width, rates, width, color=color[p], label=p)
    ax.set_xticks(np.arange(len(kinds)), kinds, rotation=20 if len(kinds) > 3 else 0)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate")
    ax.set_title("success per kind")

    ax = axes[2]
    data = [ok.loc[ok["planner"] == p, "mean_heading_change"].to_numpy(dtype=float) for p in planners]
    keep = [i for i, d in enumerate(data) if d.size]
    if keep:
        bp = ax.boxplot([data[i] for i in keep], showfliers=False, patch_artist=True)
        for patch, i in zip(bp["boxes"], keep):
            patch.set_facecolor(color[planners[i]])
            patch.set_alpha(0.6)
        ax.set_xticks(np.arange(1, len(keep) + 1), [planners[i] for i in keep], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("mean heading change (rad/step)")
    ax.set_title("heading change (reached)")
    n_maps = df["scenario_key"].nunique()
    fig.suptitle(title or f"sweep of {n_maps} maps, {len(df)} episodes")
    fig.tight_layout()
    return fig


def plot_scenarios(scenarios: Any, ncols: int = 3, title: str | None = None, path: bool = True, zoom: float | None = None) -> Figure:
    """A grid of scenarios' maps (start, goal and, with ``path``, the A* reference path).

    ``zoom``: show only the box around start, goal and path, with this margin (m), instead of
    the whole map (for large maps with short problems).
    """
    plt = _plt()
    scs = list(scenarios)
    nrows = max(1, -(-len(scs) // ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 4.2 * nrows), squeeze=False)
    for ax, sc in zip(axes.flat, scs):
        draw_world(ax, sc)
        if path:
            ref = sc.reference_path()
            p = np.asarray(ref.path)
            ax.plot(p[:, 0], p[:, 1], "-", color="tab:red", lw=1.2)
        if zoom is not None:
            pts = np.vstack([np.asarray(sc.reference_path().path), [sc.start[:2], sc.goal]])
            (x0, y0), (x1, y1) = pts.min(axis=0) - zoom, pts.max(axis=0) + zoom
            half = max(x1 - x0, y1 - y0) / 2
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
            ax.set_xlim(cx - half, cx + half)
            ax.set_ylim(cy - half, cy + half)
        ax.set_title(sc.name, fontsize=10)
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(scs):]:
        ax.set_axis_off()
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


__all__ += ["plot_scenarios", "plot_study"]
