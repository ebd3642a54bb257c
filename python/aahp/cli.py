"""The ``aahp`` command line: run an episode, compare methods as the paper's tables, draw figures.

Examples::

    aahp compare --scenario factory                 # the paper's Table 3 for our factory map
    aahp compare --scenario four_obstacles --format markdown --plot paths.png
    aahp run --scenario nine_obstacles --planner apf
    aahp run --file my_map.toml --planner aahp --gif episode.gif
    aahp plot weights --out weights.png
    aahp plot decision --scenario factory --step 30 --out step.png
    aahp run --map office.yaml --start 1,1,0 --goal 8,5 --robot-radius 0.2 --sensor-range 3.5 --step 0.5
    aahp sweep --kind boxes --maps 1000 --planners aahp,ahp,apf --workers 2 --out runs.parquet
    aahp report runs.parquet                        # the claims as rates over the maps, medians per planner
    aahp plot study runs.parquet --out study.png
    aahp plot maps --kind corridors --out corridors.png
    aahp ros sim --scenario factory_workers        # ROS 2 (aahp[ros]): the simulated world ...
    aahp ros planner --params planner.yaml          # ... and the planner node (docs/ros.md)
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import Any, Sequence

from aahp import _aahp
from aahp.studies.random_maps import KINDS
from aahp.nav.planners import SHORTCUTS
from aahp.studies.report import FORMATS, format_table
from aahp.worlds.scenario import SCENARIO_NAMES, Scenario, load_scenario, scenario
from aahp.sim import PAPER_METHODS, compare, simulate

_PLANNERS = (*SHORTCUTS, *PAPER_METHODS)


def _scenario(args: argparse.Namespace) -> Scenario:
    if getattr(args, "map", None):
        return _map_scenario(args)
    if getattr(args, "file", None):
        return load_scenario(args.file)
    return scenario(args.scenario)


def _numbers(text: str, n: tuple[int, ...], what: str) -> tuple[float, ...]:
    try:
        v = tuple(float(x) for x in text.split(","))
    except ValueError:
        v = ()
    if len(v) not in n or not all(math.isfinite(x) for x in v):
        form = " or ".join({2: "X,Y", 3: "X,Y,THETA"}[k] for k in n)
        raise _aahp.InvalidValueError(f"--{what}: expected {form} (numbers, comma-separated, no spaces), got {text!r}")
    return v


def _map_world(path: str, resolution: float | None) -> Any:
    from aahp.worlds.world import World

    ext = Path(path).suffix.lower()
    if ext in (".yaml", ".yml"):
        return World.from_ros_map(path)
    if ext == ".map":
        return World.from_movingai(path, cell_size=resolution or 1.0)
    if resolution is None:
        raise _aahp.InvalidValueError(f"--map {path}: an occupancy image needs --resolution (m per pixel)")
    return World.from_image(path, resolution)


def _map_scenario(args: argparse.Namespace) -> Scenario:
    """A map file and a real robot (``aahp run --map``): ``Scenario.for_robot`` of the flags."""
    from aahp.studies.random_maps import robot_scenario

    if not args.start or not args.goal:
        raise _aahp.InvalidValueError("--map needs --start X,Y,THETA and --goal X,Y")
    world = _map_world(args.map, args.resolution)
    start = _numbers(args.start, (2, 3), "start")
    goal = _numbers(args.goal, (2,), "goal")
    if len(start) == 2:  # no heading given: face the goal
        start = (*start, math.atan2(goal[1] - start[1], goal[0] - start[0]))
    return robot_scenario(
        world, start, goal, radius=args.robot_radius, lidar_range=args.sensor_range, step_length=args.step,
        name=Path(args.map).stem,
    )


def _add_scenario(p: argparse.ArgumentParser, maps: bool = False) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scenario", "-s", default="four_obstacles", choices=SCENARIO_NAMES, help="shipped scenario (default: %(default)s)")
    g.add_argument("--file", "-f", help="a scenario TOML file of your own (see docs/scenarios.md)")
    if not maps:
        return
    g.add_argument("--map", help="a map file: ROS map_server YAML, MovingAI .map or an occupancy image (needs --start, --goal)")
    m = p.add_argument_group("robot on a map (with --map)")
    m.add_argument("--start", metavar="X,Y[,THETA]", help="start pose (m, m, rad; without THETA: facing the goal). "
                   "A negative first number needs the = form: --start=-1.5,2,0")
    m.add_argument("--goal", metavar="X,Y", help="goal position (m)")
    m.add_argument("--robot-radius", type=float, default=0.2, help="robot radius in m (default: %(default)s)")
    m.add_argument("--sensor-range", type=float, default=3.5, help="lidar range in m (default: %(default)s)")
    m.add_argument("--step", type=float, default=None, help="step length in m (default: from radius and range, see Scenario.for_robot)")
    m.add_argument("--resolution", type=float, default=None, help="m per cell of a MovingAI map (default 1) or per pixel of an image")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="aahp",
        description="Adaptive AHP (AAHP) local path planning: run the paper's planners in its scenarios.",
        epilog="Start with:  aahp compare --scenario factory",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    c = sub.add_parser("compare", help="run every method of the paper on a scenario and print its table")
    _add_scenario(c)
    c.add_argument("--methods", "-m", nargs="+", metavar="METHOD", help=f"rows to run (default: all); any of {', '.join(repr(m) for m in PAPER_METHODS)}")
    c.add_argument("--format", choices=FORMATS, default="table", help="output format (default: %(default)s)")
    c.add_argument("--no-paper", action="store_true", help="do not show the paper's numbers beside ours")
    c.add_argument("--plot", metavar="FILE", help="also draw all paths into FILE (PNG/SVG/PDF)")

    r = sub.add_parser("run", help="run one planner on a scenario or a map file and print its metrics")
    _add_scenario(r, maps=True)
    r.add_argument("--planner", "-p", default="aahp", choices=_PLANNERS, help="planner (default: %(default)s)")
    r.add_argument("--plot", metavar="FILE", help="draw the path into FILE")
    r.add_argument("--gif", metavar="FILE", help="write an animated GIF of the episode")

    sw = sub.add_parser(
        "sweep",
        help="run planners on many random maps (or the fixed real worlds) into a Parquet directory",
        description="Run every planner on every map and store one row per episode in OUT (resumable: a rerun "
        "with the same OUT runs only what is missing). See docs/sweeps.md.",
    )
    sw.add_argument("--kind", default="boxes", help="comma-separated map kinds (default: %(default)s); known: " + ", ".join(KINDS))
    sw.add_argument("--maps", type=int, default=100, help="maps per kind (default: %(default)s)")
    sw.add_argument("--seed", type=int, default=0, help="first map seed: maps SEED .. SEED+MAPS-1 of each kind (default: %(default)s)")
    sw.add_argument("--planners", default="aahp,ahp,apf", help="comma-separated planners (default: %(default)s): shortcuts "
                    "(aahp, aahp-no-astar, ahp, apf, apf-astar), paper row names, or 'paper' for all seven planner rows")
    g = sw.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per core)")
    g.add_argument("--dask-scheduler", metavar="ADDRESS", help="run on a Dask cluster, e.g. tcp://10.0.0.1:8786 (needs aahp[dask])")
    sw.add_argument("--out", "-o", required=True, metavar="DIR", help="output directory of Parquet parts, e.g. runs.parquet")
    sw.add_argument("--batch-size", type=int, default=None, help="episodes per batch (default: automatic, at most 64)")
    sw.add_argument("--data-dir", default=None, help="directory with movingai/ and rosmaps/ (default: $AAHP_DATA, else the maps shipped in the package)")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")

    rp = sub.add_parser("report", help="the claims as rates over a sweep's maps, and the medians per planner")
    rp.add_argument("runs", help="a sweep's output directory (or a Parquet file of sweep rows)")
    rp.add_argument("--format", choices=("text", "markdown"), default="text", help="output format (default: %(default)s)")

    pl = sub.add_parser("plot", help="draw a figure: paths, weights, decision, study, maps")
    pl.add_argument("figure", choices=("paths", "weights", "decision", "study", "maps"), help="which figure")
    pl.add_argument("runs", nargs="?", help="for 'study': a sweep's output directory")
    _add_scenario(pl)
    pl.add_argument("--planner", "-p", default="aahp", choices=_PLANNERS, help="planner for 'decision' (default: %(default)s)")
    pl.add_argument("--step", type=int, default=None, help="decision step to draw (default: the step with the most distinct local winners)")
    pl.add_argument("--kind", default="boxes", help=f"for 'maps': the kind (default: %(default)s; known: {', '.join(KINDS)})")
    pl.add_argument("--seed", type=int, default=0, help="for 'maps': first seed (default: %(default)s)")
    pl.add_argument("--maps", type=int, default=6, help="for 'maps': how many (default: %(default)s)")
    pl.add_argument("--out", "-o", required=True, metavar="FILE", help="output image file")

    ros = sub.add_parser("ros", help="ROS 2 nodes (needs aahp[ros]): the planner and a simulated world",
                         description="ROS 2 nodes; arguments from --ros-args on go to ROS (remapping, parameters). "
                         "See docs/ros.md.")
    rsub = ros.add_subparsers(dest="ros_command", metavar="NODE", required=True)
    rp_ = rsub.add_parser("planner", help="node aahp_planner: /scan, /odom, /goal_pose, (/map, /plan) -> /cmd_vel, /local_plan")
    rp_.add_argument("--params", metavar="FILE", help="a ROS parameter file (aahp_planner: ros__parameters: {...})")
    rs = rsub.add_parser("sim", help="node aahp_sim: /cmd_vel -> /scan, /odom, /map, /clock")
    rs.add_argument("--scenario", "-s", required=True, metavar="NAME|FILE",
                    help="a shipped scenario, a random one by name (e.g. rosmap_walkers-0003) or a TOML file")
    rs.add_argument("--rate", type=float, default=1.0, help="times real time (default: %(default)s)")
    rs.add_argument("--lockstep", action="store_true", help="advance each period as soon as the planner answered "
                    "(planner on use_sim_time; deterministic and as fast as both can go)")
    rs.add_argument("--lockstep-timeout", type=float, default=0.5, help="wall seconds to wait for a command in lockstep (default: %(default)s)")
    rs.add_argument("--map-resolution", type=float, default=0.05, help="cell size (m) of /map for a world of shapes (default: %(default)s)")
    rs.add_argument("--duration", type=float, default=None, help="stop after this many simulated seconds")
    rs.add_argument("--write-params", metavar="FILE", help="write the planner parameter file of this scenario's robot and exit")
    return p


def _ros(args: argparse.Namespace, ros_args: list[str]) -> int:
    from aahp import ros

    if args.ros_command == "sim":
        sc = ros.find_scenario(args.scenario)
        if args.write_params:
            Path(args.write_params).write_text(ros.params_yaml(ros.planner_params(sc)), encoding="utf-8")
            print(f"wrote {args.write_params}")
            return 0
        if not (args.rate > 0 and math.isfinite(args.rate)):
            raise _aahp.InvalidValueError(f"--rate must be a positive number, got {args.rate}")
        try:
            from aahp.ros import sim_node
        except ImportError as e:
            raise ImportError(f'aahp ros needs ROS 2 for Python: pip install "aahp[ros]" ({e})') from None
        return sim_node.main(sc, ["aahp_sim", *ros_args], rate=args.rate, lockstep=args.lockstep,
                             lockstep_timeout=args.lockstep_timeout, map_resolution=args.map_resolution,
                             duration=args.duration)
    try:
        from aahp.ros import planner_node
    except ImportError as e:
        raise ImportError(f'aahp ros needs ROS 2 for Python: pip install "aahp[ros]" ({e})') from None
    extra = ["--ros-args", "--params-file", str(args.params)] if args.params else []
    if args.params and not Path(args.params).is_file():
        raise _aahp.InvalidValueError(f"--params {args.params}: no such file")
    return planner_node.main(["aahp_planner", *ros_args, *extra])


def _executor(args: argparse.Namespace) -> tuple[Any, Any]:
    """``(executor, client)`` for ``aahp sweep``: a Dask client's executor or local processes."""
    if args.dask_scheduler:
        try:
            from dask.distributed import Client
        except ImportError:
            raise ImportError('--dask-scheduler needs dask.distributed: pip install "aahp[dask]"') from None
        client = Client(args.dask_scheduler)
        return client.get_executor(), client
    from aahp.studies.sweep import local_executor

    if args.workers is not None and args.workers < 1:
        raise _aahp.InvalidValueError(f"--workers must be >= 1, got {args.workers}")
    return local_executor(args.workers), None


def _sweep(args: argparse.Namespace) -> int:
    from aahp.studies.random_maps import random_scenarios
    from aahp.studies.sweep import sweep

    kinds = [k.strip() for k in args.kind.split(",") if k.strip()]
    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    opts = {"data_dir": args.data_dir} if args.data_dir else {}
    t0 = time.perf_counter()
    scs = []
    for k in kinds:
        o = opts if k in ("movingai", "rosmaps") else {}
        scs += random_scenarios(k, args.maps, args.seed, **o)
    gen = time.perf_counter() - t0
    ex, client = _executor(args)
    try:
        df = sweep(scs, planners, executor=ex, progress=not args.no_progress, out=args.out, batch_size=args.batch_size)
    finally:
        ex.shutdown(wait=True)
        if client is not None:
            client.close()
    a = df.attrs
    print(f"{len(df)} rows ({a['ran']} run now, {a['stored']} already in {args.out}, {a['failed']} failed) on "
          f"{len(scs)} maps in {time.perf_counter() - t0:.1f} s ({gen:.1f} s generating maps)")
    for p, g in df.groupby("planner", sort=False):
        print(f"  {p}: reached {100 * float((g['outcome'] == 'reached').mean()):.1f}%")
    return 0


def _save(fig: object, path: str) -> None:
    fig.savefig(path, dpi=120, bbox_inches="tight")  # type: ignore[attr-defined]
    print(f"wrote {path}")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``aahp`` console script; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args: list[str] = []
    if "--ros-args" in argv:  # the rest is ROS's (remapping, parameters)
        i = argv.index("--ros-args")
        argv, ros_args = argv[:i], argv[i:]
    args = _parser().parse_args(argv)
    if args.command is None:
        _parser().print_help()
        return 0
    try:
        if args.command == "ros":
            return _ros(args, ros_args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "report":
            from aahp.studies.claims import format_study
            from aahp.studies.sweep import read_sweep

            print(format_study(read_sweep(args.runs), args.format), end="")
            return 0
        if args.command == "compare":
            sc = _scenario(args)
            results = compare(sc, methods=args.methods)
            paper = None if args.no_paper else sc.paper
            if args.format == "table":
                print(f"{sc.name}: {sc.description}".rstrip(": "))
            print(format_table(results, args.format, paper=paper), end="")
            if args.plot:
                from aahp.viz.plotting import plot_paths

                _save(plot_paths(sc, results), args.plot)
        elif args.command == "run":
            sc = _scenario(args)
            res = simulate(sc, args.planner)
            print(f"{sc.name} / {res.method}: {res.outcome} in {res.steps} steps, distance {res.distance:.2f} m, "
                  f"mean heading change {res.mean_heading_change:.4f} rad/step, mean safety {res.mean_safety:.4f}, "
                  f"{res.time_per_step * 1e6:.1f} us/step")
            if res.reason:
                print(f"  reason: {res.reason}")
            if args.plot or args.gif:
                from aahp.viz.plotting import animate, plot_paths

                if args.plot:
                    _save(plot_paths(sc, {res.method: res}), args.plot)
                if args.gif:
                    print(f"wrote {animate(sc, res, args.gif)}")
        elif args.command == "plot":
            from aahp.viz import plotting

            if args.figure == "weights":
                _save(plotting.plot_weight_sets(), args.out)
            elif args.figure == "study":
                from aahp.studies.sweep import read_sweep

                if not args.runs:
                    print("aahp: error: 'plot study' needs the sweep directory: aahp plot study runs.parquet --out FILE", file=sys.stderr)
                    return 2
                _save(plotting.plot_study(read_sweep(args.runs)), args.out)
            elif args.figure == "maps":
                from aahp.studies.random_maps import random_scenarios

                scs = random_scenarios(args.kind, args.maps, args.seed)
                fixed = any(sc.world.grid is not None for sc in scs)  # large real maps, short problems
                fig = plotting.plot_scenarios(scs, title=f"'{args.kind}' maps {scs[0].name} .. {scs[-1].name} with their A* paths"
                                              if scs else None, zoom=4.0 if fixed else None)
                _save(fig, args.out)
            elif args.figure == "paths":
                sc = _scenario(args)
                _save(plotting.plot_paths(sc, compare(sc)), args.out)
            else:
                sc = _scenario(args)
                res = simulate(sc, args.planner, record=True)
                if not res.decisions:
                    print("this planner records no AHP decisions", file=sys.stderr)
                    return 2
                if args.step is None:
                    k = max(range(len(res.decisions)), key=lambda i: len(res.decisions[i].local_winners))
                else:
                    k = min(max(args.step, 0), len(res.decisions) - 1)
                _save(plotting.plot_decision(sc, res.decisions[k], res), args.out)
    except _aahp.AahpError as e:
        print(f"aahp: error: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"aahp: error: {e}", file=sys.stderr)
        return 2
    return 0
