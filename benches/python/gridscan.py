"""Grid scans through Python: ``World.cast_rays`` and ``World.scan`` on ROS building maps.

Run from the repository root, after ``pip install -e .``::

    python benches/python/gridscan.py             # about half a minute
    python benches/python/gridscan.py --quick

For each map (``depot.yaml``, ``tb3_sandbox.yaml`` and the AWS warehouse PNG, shipped in
``aahp/data/rosmaps``), 200 free poses are drawn with a fixed
seed (uniform in the map, kept when their clearance is at least 0.2 m). One run casts 360 rays
(``linspace(-pi, pi, 360, endpoint=False)``) at 10 m from every pose, one ``cast_rays`` call per
pose; the figure is the median over the runs of ``360 * poses / wall time``. ``scan`` is the same
with ``World.scan(pose, 2 pi * 359 / 360, 360, 10)`` (the same fan, one degree apart). The map is
loaded once per map (``World.from_ros_map``), outside the timing.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import aahp
from aahp.random_maps import SHIPPED_DATA

MAPS = {name: SHIPPED_DATA / "rosmaps" / f"{name}.yaml" for name in ("depot", "tb3_sandbox", "warehouse")}
RAYS = 360
RANGE = 10.0
POSES = 200
CLEARANCE = 0.2


def free_poses(world: aahp.World, n: int, seed: int = 7) -> np.ndarray:
    """``n`` points uniform in the map with clearance >= ``CLEARANCE`` (fixed seed)."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = world.bounds
    out: list[np.ndarray] = []
    while len(out) < n:
        p = rng.uniform((x0, y0), (x1, y1), size=(4 * n, 2))
        keep = p[np.asarray(world.clearance(p)) >= CLEARANCE]
        out.extend(keep[: n - len(out)])
    return np.array(out)


def time_cast_rays(world: aahp.World, poses: np.ndarray, angles: np.ndarray) -> float:
    t0 = time.perf_counter()
    for p in poses:
        world.cast_rays(p, angles, RANGE)
    return len(poses) * len(angles) / (time.perf_counter() - t0)


def time_scan(world: aahp.World, poses: np.ndarray) -> float:
    fov = 2.0 * math.pi * (RAYS - 1) / RAYS
    t0 = time.perf_counter()
    for p in poses:
        world.scan((p[0], p[1], 0.0), fov, RAYS, RANGE)
    return len(poses) * RAYS / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="5 runs instead of 21")
    args = ap.parse_args()
    runs = 5 if args.quick else 21
    angles = np.linspace(-math.pi, math.pi, RAYS, endpoint=False)
    print(f"{'map':<12} {'cells':>10} {'cast_rays':>16} {'scan':>16}   (median of {runs} runs)")
    for name, path in MAPS.items():
        if not path.exists():
            print(f"{name:<12} skipped: {path} not found")
            continue
        world = aahp.World.from_ros_map(path)
        poses = free_poses(world, POSES)
        time_cast_rays(world, poses, angles)  # warm-up
        cast, scan = [], []
        for _ in range(runs):
            cast.append(time_cast_rays(world, poses, angles))
            scan.append(time_scan(world, poses))
        grid = world.grid
        cells = "" if grid is None else f"{grid.shape[1]}x{grid.shape[0]}"
        print(
            f"{name:<12} {cells:>10} {statistics.median(cast) / 1e6:>10.2f} M/s "
            f"{statistics.median(scan) / 1e6:>10.2f} M/s"
        )


if __name__ == "__main__":
    main()
