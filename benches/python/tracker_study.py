"""The scan tracker across the changing worlds (``docs/dynamic.md``, "Static or moving").

Runs ``aahp.simulate(sc, "aahp")`` (scan sensing, the defaults) on ROS-map walkers
(``rosmap_walkers``), corridors (``corridor_crossing``) and issue 16's pole fields, optionally
with tracker parameters changed by name (``aahp.Navigator(..., tracker=params)``, e.g.
``'{"noise": 0.03}'``),
and prints reached / collided counts per world.

Usage::

    python benches/python/tracker_study.py "rosmap=20000:20200,corridor=9000:9200,poles=2000:2200" ['{}']
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import functools
import json
import sys
from pathlib import Path

import aahp
import aahp.sim as sim_module
from aahp.dynamic_worlds import corridor_crossing, rosmap_walkers

sys.path.insert(0, str(Path(__file__).parent))
from pole_field import poles  # noqa: E402

WORLDS = {"rosmap": rosmap_walkers, "corridor": corridor_crossing, "poles": poles}


def _init(params: dict) -> None:
    if params:
        # simulate builds its navigator through aahp.sim's name for the class.
        sim_module.Navigator = functools.partial(sim_module.Navigator, tracker=params)  # type: ignore[misc]


def _run(job: tuple[str, int]) -> tuple[str, str, bool]:
    kind, seed = job
    r = aahp.simulate(WORLDS[kind](seed), "aahp")
    return kind, r.outcome, r.collisions > 0


def main() -> None:
    spec = sys.argv[1] if len(sys.argv) > 1 else "rosmap=0:100,corridor=5000:5200,poles=1000:1200"
    params = json.loads(sys.argv[2]) if len(sys.argv) > 2 else {}
    jobs = []
    for part in spec.split(","):
        kind, rng = part.split("=")
        lo, hi = (int(v) for v in rng.split(":"))
        jobs += [(kind, s) for s in range(lo, hi)]
    with cf.ProcessPoolExecutor(2, initializer=_init, initargs=(params,)) as ex:
        res = list(ex.map(_run, jobs, chunksize=4))
    out = []
    for kind in WORLDS:
        rs = [r for r in res if r[0] == kind]
        if rs:
            c = collections.Counter(r[1] for r in rs)
            out.append(f"{kind} reached {c['reached']}/{len(rs)}, collided {sum(r[2] for r in rs)}, {dict(sorted(c.items()))}")
    print(params or "defaults", "|", " | ".join(out))


if __name__ == "__main__":
    main()
