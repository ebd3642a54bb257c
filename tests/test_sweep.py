"""``aahp.sweep``: the same rows as ``simulate`` one by one, on local processes and on a Dask
cluster; batches; resume after a kill; a dying worker; parameter sweeps; bad ``out`` paths."""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import doctest
import hashlib
import importlib
import json
import math
import os
import pickle
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import aahp
from aahp.random_maps import SHIPPED_DATA, random_scenarios
from aahp.sweep import COLUMNS, SweepError, local_executor, read_sweep, scenario_key, sweep

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")
pytest.importorskip("tqdm")

ROOT = Path(__file__).resolve().parents[1]
DATA = SHIPPED_DATA
PLANNERS = ["aahp", "ahp", "apf"]
#: Wall-clock columns differ between any two runs; everything else must match exactly.
CLOCK = ("time_per_step", "planning_time")


class SerialExecutor(cf.Executor):
    """Runs each task at submit, in this process: deterministic order, for the kill test."""

    _max_workers = 1  # what the sweep reads to size its batches and keep two in flight

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[override]
        f: cf.Future = cf.Future()
        try:
            f.set_result(fn(*args, **kwargs))
        except BaseException as e:  # pragma: no cover - only on a bug
            f.set_exception(e)
        return f


class RecordingExecutor(SerialExecutor):
    """Keeps every batch it was given, as pickled bytes and as the object."""

    def __init__(self) -> None:
        self.batches: list = []
        self.sizes: list[int] = []

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[override]
        data = pickle.dumps(args)
        self.sizes.append(len(data))
        self.batches.append(pickle.loads(data)[0])
        return super().submit(fn, *args, **kwargs)


@dataclasses.dataclass
class Crash(aahp.AAHP):
    """AAHP that kills its worker process in one scenario (a segfault, the OOM killer...)."""

    crash_on: str = ""
    name: str = "Crash"

    def build(self, scenario, reference):  # type: ignore[override]
        if scenario.name == self.crash_on:
            os._exit(3)
        return super().build(scenario, reference)


@pytest.fixture(scope="module")
def scenarios() -> list[aahp.Scenario]:
    return [*random_scenarios("boxes", 3, seed=0), *random_scenarios("corridors", 1, seed=5), aahp.scenario("four_obstacles")]


def expected_rows(scs, planners) -> list[dict]:
    """What ``simulate`` gives one episode at a time (independent of the sweep's code)."""
    rows = []
    for sc in scs:
        try:
            ref = sc.reference_path()
            astar = (ref.grid_length, ref.length)
        except aahp.UnreachableError:
            astar = (math.nan, math.nan)
        for p in planners:
            res = aahp.simulate(sc, p)
            rows.append(
                dict(
                    scenario=sc.name,
                    planner=res.method,
                    outcome=res.outcome,
                    success=res.success,
                    reason=res.reason,
                    distance=res.distance,
                    astar_length=astar[0],
                    astar_shortcut_length=astar[1],
                    mean_heading_change=res.mean_heading_change,
                    mean_safety=res.mean_safety,
                    steps=res.steps,
                    collisions=res.collisions,
                    min_clearance=res.min_clearance,
                    time=res.time,
                    replans=res.replans,
                )
            )
    return rows


def assert_rows_equal(df, rows) -> None:
    assert len(df) == len(rows)
    for got, want in zip(df.to_dict("records"), rows):
        for k, v in want.items():
            g = got[k]
            if isinstance(v, float) and math.isnan(v):
                assert isinstance(g, float) and math.isnan(g), (k, got, want)
            else:
                assert g == v, (k, g, v, got["scenario"], got["planner"])


def without_clock(df):
    return df.drop(columns=list(CLOCK)).reset_index(drop=True)


# ---- same rows everywhere ----------------------------------------------------------------------------


def test_local_processes_give_the_rows_of_simulate_one_by_one(scenarios):
    df = sweep(scenarios, PLANNERS, progress=False)
    assert list(df.columns[: len(COLUMNS)]) == list(COLUMNS)
    assert_rows_equal(df, expected_rows(scenarios, PLANNERS))
    assert df["key"].is_unique
    assert df.attrs == {"ran": 15, "stored": 0, "failed": 0}
    assert (df["time_per_step"] > 0).all() and (df["planning_time"] > 0).all()


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("distributed")
    import logging

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.CRITICAL
    ) as cluster:
        with distributed.Client(cluster) as client:
            yield client


def test_dask_local_cluster_gives_the_same_rows_as_local_processes(scenarios, dask_client):
    on_dask = sweep(scenarios, PLANNERS, executor=dask_client.get_executor(), progress=False)
    with cf.ThreadPoolExecutor(2) as ex:
        threads = sweep(scenarios, PLANNERS, executor=ex, progress=False)
    local = sweep(scenarios, PLANNERS, progress=False)
    pd.testing.assert_frame_equal(without_clock(on_dask), without_clock(local))
    pd.testing.assert_frame_equal(without_clock(threads), without_clock(local))
    assert_rows_equal(on_dask, expected_rows(scenarios, PLANNERS))


# ---- batches -------------------------------------------------------------------------------------------


def test_batches_ship_each_scenario_once_with_all_its_planners(scenarios):
    ex = RecordingExecutor()
    df = sweep(scenarios, PLANNERS, executor=ex, progress=False, batch_size=7)
    shipped = [sc.name for b in ex.batches for sc in b.scenarios]
    assert sorted(shipped) == sorted(sc.name for sc in scenarios)  # each scenario pickled once
    for b in ex.batches:
        assert len(b.tasks) <= 7
        assert len(b.tasks) == len(b.scenarios) * len(PLANNERS)  # whole scenarios
    # one batch of two scenarios costs less than two of one: the planners are shipped once too
    assert len(ex.batches) < len(scenarios)
    assert len(df) == len(scenarios) * len(PLANNERS)


def test_a_scenario_with_more_episodes_than_a_batch_is_split(scenarios):
    ex = RecordingExecutor()
    planners = [aahp.AHP(weights=(w, 0.2, 0.8 - w)) for w in (0.2, 0.3, 0.4, 0.5, 0.6)]
    sweep(scenarios[:1], planners, executor=ex, progress=False, batch_size=2)
    assert [len(b.tasks) for b in ex.batches] == [2, 2, 1]


# ---- resume ---------------------------------------------------------------------------------------------

KILLED_SWEEP = textwrap.dedent(
    """
    import importlib, os, sys
    sys.path.insert(0, {tests!r})
    sw = importlib.import_module("aahp.sweep")
    from test_sweep import SerialExecutor
    from aahp.random_maps import random_scenarios

    real, count = sw.simulate, [0]

    def dying(*args, **kwargs):
        count[0] += 1
        if count[0] > int(sys.argv[2]):
            os._exit(9)  # killed: no cleanup, no flush
        return real(*args, **kwargs)

    sw.simulate = dying
    sw.sweep(random_scenarios("boxes", 6, seed=0), ["aahp", "apf"], executor=SerialExecutor(),
             out=sys.argv[1], batch_size=2, progress=False)
    """
)


def test_a_killed_sweep_resumes_without_a_lost_or_repeated_row(tmp_path):
    out = tmp_path / "runs.parquet"
    script = tmp_path / "killed.py"
    script.write_text(KILLED_SWEEP.format(tests=str(Path(__file__).parent)))
    # 12 episodes in batches of one scenario (2 episodes), two batches in flight: the process dies
    # in the 10th episode, after batches 1-4 were written, with batch 5 half done.
    proc = subprocess.run([sys.executable, str(script), str(out), "9"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 9, proc.stderr
    stored = read_sweep(out)
    assert len(stored) == 8 and stored["key"].is_unique
    scs = random_scenarios("boxes", 6, seed=0)
    resumed = sweep(scs, ["aahp", "apf"], executor=SerialExecutor(), out=out, progress=False)
    assert resumed.attrs == {"ran": 4, "stored": 8, "failed": 0}
    assert resumed["key"].is_unique and len(resumed) == 12
    fresh = sweep(scs, ["aahp", "apf"], executor=SerialExecutor(), progress=False)
    pd.testing.assert_frame_equal(without_clock(resumed), without_clock(fresh))
    again = sweep(scs, ["aahp", "apf"], executor=SerialExecutor(), out=out, progress=False)
    assert again.attrs["ran"] == 0 and len(read_sweep(out)) == 12  # nothing run twice, nothing stored twice
    assert not list(out.glob(".*.tmp"))


def test_a_longer_sweep_runs_only_the_new_pairs(tmp_path, scenarios):
    out = tmp_path / "runs.parquet"
    first = sweep(scenarios[:2], ["aahp"], executor=SerialExecutor(), out=out, progress=False)
    more = sweep(scenarios[:3], ["aahp", "apf"], executor=SerialExecutor(), out=out, progress=False)
    assert first.attrs["ran"] == 2 and more.attrs == {"ran": 4, "stored": 2, "failed": 0}
    assert list(more["scenario"]) == [s.name for s in scenarios[:3] for _ in range(2)]
    assert len(read_sweep(out)) == 6


# ---- failures --------------------------------------------------------------------------------------------


def test_a_dying_worker_is_retried_once_then_reported_and_the_sweep_goes_on(tmp_path, scenarios):
    out = tmp_path / "runs.parquet"
    scs = scenarios[:3]
    crash = Crash(crash_on=scs[1].name)
    df = sweep(scs, ["aahp", crash], progress=False, out=out, batch_size=4)
    bad = df[(df["scenario"] == scs[1].name) & (df["planner"] == "Crash")]
    assert len(bad) == 1 and bad["outcome"].item() == "error"
    assert "worker died twice" in bad["reason"].item()
    good = df.drop(bad.index)
    assert (good["outcome"] != "error").all()
    # every other episode ran normally: Crash is AAHP elsewhere
    want = expected_rows(scs, ["aahp"])
    assert_rows_equal(good[good["planner"] == "AAHP"].reset_index(drop=True), want)
    crash_rows = good[good["planner"] == "Crash"]
    assert list(crash_rows["distance"]) == [r["distance"] for r in want if r["scenario"] != scs[1].name]
    assert df.attrs["failed"] == 1 and df.attrs["ran"] == 5
    # the failed row is not stored: a rerun tries it again (and it fails again)
    assert len(read_sweep(out)) == 5
    again = sweep(scs, ["aahp", crash], progress=False, out=out)
    assert again.attrs == {"ran": 0, "stored": 5, "failed": 1}


def test_a_dying_dask_worker_is_retried_then_reported(scenarios, dask_client):
    scs = scenarios[:2]
    df = sweep(scs, ["apf", Crash(crash_on=scs[0].name)], executor=dask_client.get_executor(), progress=False)
    assert list(df["outcome"] == "error") == [False, True, False, False]
    assert "KilledWorker" in df["reason"][1] and df.attrs["failed"] == 1


class KilledWorker(Exception):
    """Named as Dask's: the sweep tells a dead worker by the exception's name."""


class KeyedExecutor(SerialExecutor):
    """Keys each task by a hash of its arguments and keeps the futures, as Dask does (``pure=True``).

    The first task that holds episode 1 fails as if its worker had died (an innocent episode queued
    on a worker that a crashing one killed); any submission whose arguments hash the same is given
    the stored failure back."""

    def __init__(self) -> None:
        self.futures: dict[bytes, cf.Future] = {}
        self.killed = False

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[override]
        key = hashlib.sha256(pickle.dumps(args)).digest()
        if key not in self.futures:
            if not self.killed and any(t == 1 for t, _, _ in args[0].tasks):
                self.killed = True
                fut: cf.Future = cf.Future()
                fut.set_exception(KilledWorker("4 workers died while trying to run it"))
                self.futures[key] = fut
            else:
                self.futures[key] = super().submit(fn, *args, **kwargs)
        return self.futures[key]


def test_a_retry_is_a_new_task_to_an_executor_that_keys_tasks_by_their_arguments(scenarios):
    # CI once failed here on Dask: the retry of an innocent episode had the same key as its first
    # attempt, and the scheduler gave back the stored KilledWorker.
    df = sweep(scenarios[:1], ["apf", "aahp"], executor=KeyedExecutor(), progress=False)
    assert list(df["outcome"]) == [aahp.simulate(scenarios[0], p).outcome for p in ("apf", "aahp")]
    assert df.attrs["failed"] == 0


def test_a_given_process_pool_that_breaks_is_replaced_and_left_to_its_owner(scenarios):
    sc = scenarios[0]
    with local_executor(1) as ex:
        with pytest.warns(UserWarning, match="broke the process pool"):
            df = sweep([sc], [Crash(crash_on=sc.name), "apf"], executor=ex, progress=False)
    assert list(df["outcome"]) == ["error", aahp.simulate(sc, "apf").outcome]
    assert df.attrs["failed"] == 1


def test_an_aahp_error_in_an_episode_is_an_error_row_and_stored(tmp_path):
    # a wall across the map: the goal is unreachable, so A*-based planners raise UnreachableError
    world = aahp.World(size=(40, 20), obstacles=[aahp.Rect(19, 0, 21, 20)])
    sc = aahp.Scenario(world=world, start=(5, 10, 0), goal=(35, 10), name="walled")
    out = tmp_path / "runs.parquet"
    df = sweep([sc], ["aahp", "apf"], executor=SerialExecutor(), progress=False, out=out)
    a, p = df.iloc[0], df.iloc[1]
    assert a["outcome"] == "error" and a["reason"].startswith("UnreachableError:")
    assert math.isnan(a["astar_length"]) and math.isnan(p["astar_length"])
    assert p["outcome"] in aahp.OUTCOMES and p["outcome"] != "reached"
    assert len(read_sweep(out)) == 2  # deterministic errors are results: not rerun


def test_a_bug_in_an_episode_stops_the_sweep_and_names_the_episode(scenarios):
    @dataclasses.dataclass
    class Broken(aahp.AHP):
        def build(self, scenario, reference):  # type: ignore[override]
            raise ZeroDivisionError("planner bug")

    with pytest.raises(ZeroDivisionError) as e:
        sweep(scenarios[:1], [Broken()], executor=SerialExecutor(), progress=False)
    assert any(scenarios[0].name in n for n in e.value.__notes__)


def test_unknown_planner_lists_the_valid_ones(scenarios):
    with pytest.raises(aahp.UnknownMethodError) as e:
        sweep(scenarios, ["aahp", "dijkstra"], progress=False)
    msg = str(e.value)
    assert "dijkstra" in msg and "'aahp'" in msg and "'apf-astar'" in msg and "'AHP with W_obj3'" in msg
    with pytest.raises(aahp.UnknownMethodError, match="astar_length"):
        sweep(scenarios, ["A* Path"], progress=False)
    with pytest.raises(aahp.UnknownMethodError, match="listed twice"):
        sweep(scenarios, ["aahp", aahp.AAHP()], progress=False)


def test_a_scenario_listed_twice_is_an_error(scenarios):
    with pytest.raises(SweepError, match="appears twice"):
        sweep([scenarios[0], scenarios[0]], ["aahp"], progress=False)


# ---- out: foreign and corrupt paths are errors, never overwritten -------------------------------------


def test_a_file_as_out_is_an_error_and_left_untouched(tmp_path, scenarios):
    f = tmp_path / "runs.parquet"
    f.write_bytes(b"PAR1 something else entirely")
    with pytest.raises(SweepError, match="is a file"):
        sweep(scenarios[:1], ["aahp"], progress=False, out=f)
    assert f.read_bytes() == b"PAR1 something else entirely"


def test_a_foreign_directory_is_an_error_and_left_untouched(tmp_path, scenarios):
    d = tmp_path / "runs.parquet"
    d.mkdir()
    (d / "notes.txt").write_text("mine")
    with pytest.raises(SweepError, match="not a sweep directory"):
        sweep(scenarios[:1], ["aahp"], progress=False, out=d)
    assert [p.name for p in d.iterdir()] == ["notes.txt"]


def test_corrupt_parts_and_markers_are_errors_and_left_untouched(tmp_path, scenarios):
    d = tmp_path / "runs.parquet"
    sweep(scenarios[:1], ["aahp"], executor=SerialExecutor(), progress=False, out=d)
    part = next(d.glob("part-*.parquet"))
    part.write_bytes(part.read_bytes()[:50])  # truncated, as by a full disk
    before = sorted((p.name, p.read_bytes()) for p in d.iterdir())
    with pytest.raises(SweepError, match="not a readable Parquet part"):
        sweep(scenarios[:1], ["aahp"], executor=SerialExecutor(), progress=False, out=d)
    with pytest.raises(SweepError, match="not a readable Parquet part"):
        read_sweep(d)
    assert sorted((p.name, p.read_bytes()) for p in d.iterdir()) == before
    # a Parquet part of someone else's table
    part.unlink()
    pd.DataFrame({"a": [1]}).to_parquet(d / "part-foreign.parquet")
    with pytest.raises(SweepError, match="not written by aahp.sweep"):
        read_sweep(d)
    (d / "part-foreign.parquet").unlink()
    (d / "_aahp_sweep.json").write_text(json.dumps({"format": "aahp.sweep", "version": 99}))
    with pytest.raises(SweepError, match="version 99"):
        sweep(scenarios[:1], ["aahp"], progress=False, out=d)
    (d / "_aahp_sweep.json").write_text("{not json")
    with pytest.raises(SweepError, match="unreadable sweep marker"):
        sweep(scenarios[:1], ["aahp"], progress=False, out=d)


def test_read_sweep_reads_an_exported_file_and_rejects_others(tmp_path, scenarios):
    df = sweep(scenarios[:2], ["aahp"], executor=SerialExecutor(), progress=False)
    df.to_parquet(tmp_path / "all.parquet")
    back = read_sweep(tmp_path / "all.parquet")
    pd.testing.assert_frame_equal(back, df, check_dtype=False)
    pd.DataFrame({"x": [1.0]}).to_parquet(tmp_path / "other.parquet")
    with pytest.raises(SweepError, match="not a table of sweep rows"):
        read_sweep(tmp_path / "other.parquet")
    with pytest.raises(SweepError, match="no such sweep directory"):
        read_sweep(tmp_path / "missing")


# ---- planners, parameters and keys ----------------------------------------------------------------------


def test_swept_parameters_become_columns_and_labels(scenarios):
    weights = [(0.6, 0.2, 0.2), (0.2, 0.2, 0.6)]
    planners = [*(aahp.AHP(weights=w) for w in weights), ("AAHP, 6 m ahead", aahp.AAHP(lookahead=6.0)), "aahp"]
    df = sweep(scenarios[:2], planners, executor=SerialExecutor(), progress=False)
    assert list(df.columns[len(COLUMNS):]) == ["weights", "lookahead"]
    assert list(dict.fromkeys(df["planner"])) == [
        "AHP (weights=(0.6, 0.2, 0.2))", "AHP (weights=(0.2, 0.2, 0.6))", "AAHP, 6 m ahead", "AAHP"
    ]
    first = df[df["scenario"] == scenarios[0].name].set_index("planner")
    assert first.loc["AAHP, 6 m ahead", "lookahead"] == 6.0 and math.isnan(first.loc["AAHP", "lookahead"])
    assert first.loc["AHP (weights=(0.2, 0.2, 0.6))", "weights"] == "(0.2, 0.2, 0.6)"
    assert first["weights"].isna().sum() == 2  # AAHP has no weights
    for label, p in (("AHP (weights=(0.2, 0.2, 0.6))", aahp.AHP(weights=(0.2, 0.2, 0.6))), ("AAHP, 6 m ahead", aahp.AAHP(lookahead=6.0))):
        assert first.loc[label, "distance"] == aahp.simulate(scenarios[0], p).distance


def test_paper_expands_to_the_seven_planner_rows(scenarios):
    df = sweep(scenarios[:1], "paper", executor=SerialExecutor(), progress=False)
    assert list(df["planner"]) == [m for m in aahp.PAPER_METHODS if m != "A* Path"]


def test_scenario_keys_follow_the_content_not_the_object(scenarios):
    sc = scenarios[0]
    twin = pickle.loads(pickle.dumps(sc))
    assert scenario_key(twin) == scenario_key(sc) == scenario_key(random_scenarios("boxes", 1, seed=0)[0])
    assert scenario_key(sc).startswith("boxes-0000#")
    moved = dataclasses.replace(sc, goal=(94.0, 95.0))
    smaller = dataclasses.replace(sc, robot_radius=0.9)
    renamed = dataclasses.replace(sc, name="other")
    described = dataclasses.replace(sc, description="changed")
    keys = {scenario_key(s) for s in (sc, moved, smaller, renamed)}
    assert len(keys) == 4 and scenario_key(described) == scenario_key(sc)
    occ = np.zeros((8, 8), dtype=bool)
    occ[4, 2:6] = True
    a = aahp.Scenario(world=aahp.World.from_grid(occ, resolution=0.5), start=(0.6, 0.6, 0.0), goal=(3.4, 3.4), robot_radius=0.1)
    occ[4, 6] = True
    b = aahp.Scenario(world=aahp.World.from_grid(occ, resolution=0.5), start=(0.6, 0.6, 0.0), goal=(3.4, 3.4), robot_radius=0.1)
    assert scenario_key(a) != scenario_key(b)


def test_worlds_pickle_and_round_trip_exactly():
    rng = np.random.default_rng(3)
    pts = rng.uniform(0, 20, size=(200, 2))
    angles = rng.uniform(-np.pi, np.pi, size=64)
    occ = rng.random((30, 40)) < 0.2
    worlds = [
        aahp.World(size=(20, 20), obstacles=[aahp.Rect(2, 2, 5, 7), aahp.Circle(12, 12, 3.3), aahp.Polygon([(14, 2), (19, 3), (16, 8)])], origin=(0.5, -0.25)),
        aahp.World.from_grid(occ, resolution=0.5, origin=(-1.0, 2.0)),
    ]
    worlds.append(aahp.World.from_ros_map(DATA / "rosmaps" / "tb3_sandbox.yaml"))
    for w in worlds:
        back = pickle.loads(pickle.dumps(w))
        assert type(back) is aahp.World
        assert (back.size, back.origin, back.obstacles) == (w.size, w.origin, w.obstacles)
        if w.grid is not None:
            assert np.array_equal(back.grid.occupied, w.grid.occupied)
            assert (back.grid.resolution, back.grid.origin) == (w.grid.resolution, w.grid.origin)
        else:
            assert back.grid is None
        assert np.array_equal(back.clearance(pts), w.clearance(pts))
        for o in pts[:10]:
            assert np.array_equal(back.cast_rays(o, angles, 30.0), w.cast_rays(o, angles, 30.0))


# ---- progress ------------------------------------------------------------------------------------------


def test_progress_bar_on_stderr_only_when_asked(capfd, scenarios):
    sweep(scenarios[:1], ["aahp"], executor=SerialExecutor(), progress=True)
    out, err = capfd.readouterr()
    assert "sweep" in err and "1/1" in err and out == ""
    sweep(scenarios[:1], ["aahp"], executor=SerialExecutor(), progress=False)
    out, err = capfd.readouterr()
    assert err == "" and out == ""


def test_docstring_examples():
    # importlib: once aahp exports the function aahp.sweep, the attribute is no longer the module
    sweep_module = importlib.import_module("aahp.sweep")
    result = doctest.testmod(sweep_module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
