"""Studies at scale: every (scenario, planner) episode of a study, on any executor, as one table.

``aahp.sweep(scenarios, planners)`` runs :func:`aahp.simulate` for every pair and returns a
``pandas.DataFrame`` with one row per pair (columns: :data:`COLUMNS`, then one column per swept
planner parameter). Design (the choices and their reasons are in ``docs/sweeps.md``):

- **Executors.** Work goes to any :class:`concurrent.futures.Executor`: ``None`` starts local
  processes, one per core (``forkserver`` start method: a script that calls ``sweep`` needs the
  usual ``if __name__ == "__main__":`` guard); ``dask.distributed.Client(...).get_executor()`` runs
  it on a Dask cluster.
- **Batches.** Episodes are shipped in batches of whole scenarios (all their planners), so a
  scenario is pickled and its A* path planned once per batch. At most two batches per worker are in
  flight at a time.
- **Keys.** Every scenario has a content key, its name plus a hash of every field that changes an
  episode (:func:`scenario_key`); every planner a label and a hash of its parameters
  (:func:`planner_key`). The row key is both.
- **Resume.** With ``out=`` the rows of each batch are written as soon as it returns, as one
  Parquet file in the ``out`` directory (written to a hidden temporary name, then renamed: a kill
  leaves no half-written part). A rerun with the same ``out`` runs only the keys not in it. A path
  that is not a sweep directory is an error, never overwritten.
- **Failures.** An :class:`aahp.AahpError` raised by an episode (say, an unreachable goal for an
  A*-based planner) is a row with outcome ``"error"`` and the message as its reason, stored like
  any other. A worker that dies (a crash, the out-of-memory killer) fails its batch; the batch is
  retried once, one episode at a time with nothing else in flight, and an episode that kills its
  worker again is returned as an ``"error"`` row naming the cause. Such rows are not stored, so a
  rerun tries them again. Any other exception is a bug: it stops the sweep (finished batches are
  kept).

>>> from concurrent.futures import ThreadPoolExecutor
>>> from aahp.random_maps import random_scenarios
>>> scs = random_scenarios("boxes", 2, seed=0)
>>> with ThreadPoolExecutor(1) as ex:
...     df = sweep(scs, ["aahp", "apf"], executor=ex, progress=False)
>>> df[["scenario", "planner"]].values.tolist()
[['boxes-0000', 'AAHP'], ['boxes-0000', 'APF'], ['boxes-0001', 'AAHP'], ['boxes-0001', 'APF']]
>>> bool(df["outcome"].isin(["reached", "stuck", "loop", "collision", "max_steps"]).all())
True
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import json
import math
import multiprocessing
import os
import sys
import time
import uuid
from collections import deque
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence, Union

import numpy as np

from aahp import _aahp
from aahp.nav.planners import Planner, paper_planners, planner_from_name
from aahp.studies.random_maps import parse_name
from aahp.worlds.scenario import Scenario
from aahp.sim import Result, simulate
from aahp.worlds.world import Circle, Polygon, Rect, World

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["COLUMNS", "SweepError", "local_executor", "planner_key", "read_sweep", "scenario_key", "sweep"]

#: A planner spec: a name (``"aahp"``, a paper row, or ``"paper"`` for all seven rows), a planner
#: object, or ``(label, name or planner)``.
PlannerSpec = Union[str, Planner, tuple[str, Union[str, Planner]]]

#: The columns of every sweep row, with their types (swept parameters follow them).
COLUMNS: dict[str, str] = {
    "key": "str",  # scenario_key + "|" + planner_key: unique per row
    "scenario": "str",
    "scenario_key": "str",
    "kind": "str",  # the random kind (aahp.random_scenarios), else the scenario's name
    "seed": "Int64",  # the map seed of a random scenario, else <NA>
    "planner": "str",  # the label
    "planner_key": "str",
    "outcome": "str",  # aahp.OUTCOMES, or "error"
    "success": "bool",
    "reason": "str",
    "distance": "float64",  # m
    "astar_length": "float64",  # m: the A* grid path (the paper's "A* Path" row); NaN if unreachable
    "astar_shortcut_length": "float64",  # m: its line-of-sight shortcut, what AAHP follows
    "mean_heading_change": "float64",  # rad per step
    "mean_safety": "float64",
    "steps": "int64",
    "collisions": "int64",
    "min_clearance": "float64",  # m, from the robot's disc
    "time": "float64",  # s, simulated
    "collision": "bool",  # outcome == "collision"
    "timeout": "bool",  # outcome == "max_steps" (the step limit or the scenario's time_limit)
    "time_to_goal": "float64",  # s: time when the goal was reached, NaN otherwise
    "discomfort": "float64",  # fraction of time with a mover within 0.2 m of the robot's disc
    "min_separation": "float64",  # m: smallest gap robot disc - mover disc (inf without movers)
    "replans": "int64",
    "time_per_step": "float64",  # s, wall clock
    "planning_time": "float64",  # s, wall clock
}

#: Columns added with the crowd metrics, and their value in parts written before them.
_CROWD_COLUMNS: dict[str, Any] = {"collision": False, "timeout": False, "time_to_goal": math.nan,
                                  "discomfort": math.nan, "min_separation": math.nan}

_MARKER = "_aahp_sweep.json"
_FORMAT = {"format": "aahp.sweep", "version": 1}


class SweepError(_aahp.AahpError):
    """A sweep's ``out`` is not a sweep directory, is corrupt, or the inputs are inconsistent."""


# ---- content keys ---------------------------------------------------------------------------------


def _digest(data: bytes) -> str:
    return hashlib.blake2b(data, digest_size=8).hexdigest()


def _canon(v: Any) -> Any:
    """A JSON-able, exact and stable form of ``v`` (numbers as float hex, arrays by hash)."""
    if v is None or isinstance(v, (bool, np.bool_, str)):
        return v if not isinstance(v, np.bool_) else bool(v)
    if isinstance(v, (int, float, np.integer, np.floating)):
        return float(v).hex()
    if isinstance(v, World):
        g = v.grid
        body: dict[str, Any] = {"size": _canon(v.size), "origin": _canon(v.origin)}
        if g is not None:
            body["grid"] = {"occupied": _canon(np.asarray(g.occupied)), "resolution": _canon(g.resolution), "origin": _canon(g.origin)}
        else:
            body["obstacles"] = _obstacles(v.obstacles)
        return {"__type__": "World", **body}
    if isinstance(v, np.ndarray):
        a = np.ascontiguousarray(v)
        return {"__type__": "ndarray", "dtype": a.dtype.str, "shape": list(a.shape), "data": _digest(a.tobytes())}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        body = {f.name: _canon(getattr(v, f.name)) for f in dataclasses.fields(v) if not f.name.startswith("_")}
        return {"__type__": type(v).__qualname__, **body}
    if isinstance(v, Mapping):
        return {"__type__": "map", "items": sorted(([_canon(k), _canon(x)] for k, x in v.items()), key=json.dumps)}
    if isinstance(v, (list, tuple)):
        return [_canon(x) for x in v]
    raise TypeError(f"cannot derive a content key from a {type(v).__name__}: {v!r}")


def _obstacles(obs: Sequence[Any]) -> Any:
    """The obstacles' kinds and the hash of all their coordinates (fast: maps have hundreds)."""
    kinds: list[str] = []
    nums: list[float] = []
    for o in obs:
        if isinstance(o, Rect):
            kinds.append("r")
            nums += (o.x0, o.y0, o.x1, o.y1)
        elif isinstance(o, Circle):
            kinds.append("c")
            nums += (o.cx, o.cy, o.r)
        elif isinstance(o, Polygon):
            kinds.append(f"p{len(o.points)}")
            nums += [c for pt in o.points for c in pt]
        else:
            return _canon(list(obs))
    return {"kinds": ",".join(kinds), "coords": _digest(np.asarray(nums, dtype="<f8").tobytes())}


def _hash(v: Any) -> str:
    return _digest(json.dumps(_canon(v), sort_keys=True, separators=(",", ":")).encode())


#: Scenario fields that do not change an episode (display only).
_DISPLAY_FIELDS = ("name", "description", "paper")


def scenario_key(sc: Scenario) -> str:
    """A deterministic content key: ``f"{name}#{hash}"``, the hash over every public field that
    changes an episode (the world's geometry, start, goal, robot, sensor, A* and simulation
    settings; not the name, description or the paper's numbers).

    >>> import dataclasses, aahp
    >>> a, b = aahp.scenario("factory"), aahp.scenario("factory")
    >>> scenario_key(a) == scenario_key(b)
    True
    >>> c = dataclasses.replace(a, robot_radius=0.9)
    >>> scenario_key(a) == scenario_key(c), scenario_key(a).split("#")[0]
    (False, 'factory')
    """
    content = {f.name: getattr(sc, f.name) for f in dataclasses.fields(sc) if f.name not in _DISPLAY_FIELDS}
    return f"{sc.name}#{_hash(content)}"


def _planner_content(p: Planner) -> Any:
    if dataclasses.is_dataclass(p):
        return p
    return {"__type__": type(p).__qualname__, **{k: v for k, v in vars(p).items() if not k.startswith("_")}}


def planner_key(label: str, planner: Planner) -> str:
    """``f"{label}#{hash}"``, the hash over the planner's class and parameters.

    >>> import aahp
    >>> planner_key("AAHP", aahp.AAHP()) == planner_key("AAHP", aahp.planners.planner_from_name("aahp"))
    True
    """
    return f"{label}#{_hash({'class': type(planner).__qualname__, 'params': _planner_content(planner)})}"


# ---- planners and their swept parameters ----------------------------------------------------------


@dataclasses.dataclass
class _Entry:
    label: str
    planner: Planner
    params: dict[str, Any]
    key: str = ""


def _resolve(spec: Any) -> list[tuple[str | None, Planner]]:
    if isinstance(spec, str):
        if spec.strip() == "paper":
            return [(None, p) for p in paper_planners().values()]
        if spec.strip() == "A* Path":
            raise _aahp.UnknownMethodError("'A* Path' is not a planner: every row carries the A* grid length as astar_length")
        return [(None, planner_from_name(spec))]
    if isinstance(spec, Planner):
        return [(None, spec)]
    if isinstance(spec, tuple) and len(spec) == 2 and isinstance(spec[0], str):
        label, p = spec
        if isinstance(p, str) and p.strip() == "paper":
            raise _aahp.UnknownMethodError(f"planners: the label {label!r} needs one planner, not 'paper'")
        if isinstance(p, (str, Planner)):
            return [(label, _resolve(p)[0][1])]
    raise _aahp.UnknownMethodError(
        f"planners: expected names, planner objects or (label, planner) pairs, got {type(spec).__name__} {spec!r}"
    )


def _flat_params(p: Planner) -> dict[str, Any]:
    if not dataclasses.is_dataclass(p):
        return {k: v for k, v in vars(p).items() if not k.startswith("_")}
    out: dict[str, Any] = {}
    for f in dataclasses.fields(p):
        if f.name == "name":
            continue
        v = getattr(p, f.name)
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            for g in dataclasses.fields(v):
                out[f"{f.name}.{g.name}"] = getattr(v, g.name)
        else:
            out[f.name] = v
    return out


def _scalar(v: Any) -> Any:
    if v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, np.ndarray):
        return repr(v.tolist()) if v.size <= 12 else f"array{v.shape}#{_digest(np.ascontiguousarray(v).tobytes())}"
    return repr(v)


def _entries(planners: PlannerSpec | Iterable[PlannerSpec]) -> list[_Entry]:
    specs: list[Any] = [planners] if isinstance(planners, (str, Planner)) else list(planners)
    if not specs:
        raise _aahp.UnknownMethodError("planners: give at least one planner")
    resolved = [rp for s in specs for rp in _resolve(s)]
    flat = [_flat_params(p) for _, p in resolved]
    # A parameter is swept when it differs among the planners of one class.
    swept: dict[str, None] = {}
    by_class: dict[type, list[int]] = {}
    for i, (_, p) in enumerate(resolved):
        by_class.setdefault(type(p), []).append(i)
    for idx in by_class.values():
        for name in dict.fromkeys(k for i in idx for k in flat[i]):
            if len({repr(_scalar(flat[i].get(name))) for i in idx}) > 1:
                swept[name] = None
    entries = []
    for (label, p), fl in zip(resolved, flat):
        params = {k: _scalar(fl[k]) if k in fl else None for k in swept}
        entries.append(_Entry(label or str(getattr(p, "name", type(p).__name__)), p, params))
    # Two planners under one label: name them by what differs.
    new = []
    for e in entries:
        same = [x for x in entries if x.label == e.label]
        shown = {k: v for k, v in e.params.items() if len({repr(x.params.get(k)) for x in same}) > 1}
        new.append(f"{e.label} ({', '.join(f'{k}={v}' for k, v in shown.items())})" if len(same) > 1 and shown else e.label)
    for e, label in zip(entries, new):
        e.label = label
    for e in entries:
        e.key = planner_key(e.label, e.planner)
    seen: dict[str, str] = {}
    for e in entries:
        if e.key in seen:
            raise _aahp.UnknownMethodError(f"planners: {e.label!r} is listed twice with the same parameters")
        seen[e.key] = e.label
    # One type per parameter column: mixed types become their repr.
    for k in swept:
        types = {type(e.params[k]) for e in entries if e.params[k] is not None}
        if len(types) > 1 and types != {int, float}:
            for e in entries:
                if e.params[k] is not None:
                    e.params[k] = repr(e.params[k])
        elif types == {int, float}:
            for e in entries:
                if e.params[k] is not None:
                    e.params[k] = float(e.params[k])
    return entries


# ---- the worker side --------------------------------------------------------------------------------


@dataclasses.dataclass
class _Batch:
    """What one task ships: its scenarios and planners once, and the episodes to run."""

    scenarios: list[Scenario]
    planners: list[Planner]
    tasks: list[tuple[int, int, int]]  # (task id, scenario index, planner index)
    # Unique per submission. Dask keys a task by a hash of its arguments: without this, a retry of a
    # batch whose worker died would be the same task, and could be answered with the stored failure.
    submission: str = ""


def _astar(sc: Scenario) -> dict[str, float]:
    try:
        ref = sc.reference_path()
    except _aahp.UnreachableError:
        return {"astar_length": math.nan, "astar_shortcut_length": math.nan}
    return {"astar_length": float(ref.grid_length), "astar_shortcut_length": float(ref.length)}


def _metrics(res: Result) -> dict[str, Any]:
    return {
        "outcome": res.outcome,
        "success": res.success,
        "reason": res.reason,
        "distance": float(res.distance),
        "mean_heading_change": float(res.mean_heading_change),
        "mean_safety": float(res.mean_safety),
        "steps": int(res.steps),
        "collisions": int(res.collisions),
        "min_clearance": float(res.min_clearance),
        "time": float(res.time),
        "collision": res.outcome == "collision",
        "timeout": res.timeout,
        "time_to_goal": float(res.time) if res.success else math.nan,
        "discomfort": float(res.discomfort),
        "min_separation": float(res.min_separation),
        "replans": int(res.replans),
        "time_per_step": float(res.time_per_step),
        "planning_time": float(res.planning_time),
    }


def _error(reason: str) -> dict[str, Any]:
    return {
        "outcome": "error",
        "success": False,
        "reason": reason,
        "distance": math.nan,
        "mean_heading_change": math.nan,
        "mean_safety": math.nan,
        "steps": 0,
        "collisions": 0,
        "min_clearance": math.nan,
        "time": math.nan,
        "collision": False,
        "timeout": False,
        "time_to_goal": math.nan,
        "discomfort": math.nan,
        "min_separation": math.nan,
        "replans": 0,
        "time_per_step": math.nan,
        "planning_time": math.nan,
    }


def _run_batch(batch: _Batch) -> list[tuple[int, dict[str, Any]]]:
    """Run a batch's episodes (in the worker): ``[(task id, metrics)]``."""
    out = []
    astar: dict[int, dict[str, float]] = {}
    for tid, si, pi in batch.tasks:
        sc, p = batch.scenarios[si], batch.planners[pi]
        if si not in astar:
            astar[si] = _astar(sc)
        try:
            row = _metrics(simulate(sc, p))
        except _aahp.AahpError as e:
            row = _error(f"{type(e).__name__}: {e}")
        except Exception as e:
            e.add_note(f"aahp.sweep: in the episode of scenario {sc.name!r} with planner {p!r}")
            raise
        row.update(astar[si])
        out.append((tid, row))
    return out


# ---- the Parquet directory --------------------------------------------------------------------------


def _need(module: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(f'aahp.sweep needs {module.split(".")[0]}: pip install "aahp[sweep]"') from e


class _Store:
    """A directory of Parquet parts, one per batch, with a marker file saying it is ours."""

    def __init__(self, path: str | os.PathLike[str], create: bool) -> None:
        self.path = Path(path)
        p = self.path
        if p.exists() and not p.is_dir():
            raise SweepError(
                f"{p}: is a file; a sweep's out is a directory of Parquet parts written by aahp.sweep. "
                "Choose another path (the file is left as it is)."
            )
        marker = p / _MARKER
        if p.is_dir() and not marker.exists():
            if any(p.iterdir()):
                raise SweepError(f"{p}: is not a sweep directory (no {_MARKER}) and not empty; choose another path (nothing was changed)")
        if marker.exists():
            try:
                meta = json.loads(marker.read_text())
            except (OSError, ValueError) as e:
                raise SweepError(f"{marker}: unreadable sweep marker ({e}); nothing was changed") from None
            if not isinstance(meta, dict) or meta.get("format") != _FORMAT["format"]:
                raise SweepError(f"{marker}: not an aahp sweep marker; nothing was changed")
            if meta.get("version") != _FORMAT["version"]:
                raise SweepError(f"{marker}: sweep format version {meta.get('version')!r}, this aahp reads {_FORMAT['version']}")
        elif create:
            p.mkdir(parents=True, exist_ok=True)
            tmp = p / f".{_MARKER}.{uuid.uuid4().hex}"
            tmp.write_text(json.dumps({**_FORMAT, "created": time.strftime("%Y-%m-%dT%H:%M:%S%z")}))
            os.replace(tmp, marker)
        else:
            raise SweepError(f"{p}: no such sweep directory")
        if create:  # parts a killed run was writing
            for f in p.glob(".part-*.tmp"):
                f.unlink()

    def parts(self) -> list[Path]:
        return sorted(self.path.glob("part-*.parquet"))

    def read(self) -> pd.DataFrame:
        pd = _need("pandas")
        pq = _need("pyarrow.parquet")
        frames = []
        for f in self.parts():
            try:
                t = pq.read_table(f)
            except Exception as e:  # pyarrow raises ArrowInvalid, OSError, ...
                raise SweepError(f"{f}: not a readable Parquet part ({e}); nothing was changed") from None
            missing = [c for c in COLUMNS if c not in t.column_names and c not in _CROWD_COLUMNS]
            if missing:
                raise SweepError(f"{f}: not written by aahp.sweep (no column(s) {', '.join(missing)}); nothing was changed")
            part = t.to_pandas()
            for c, v in _CROWD_COLUMNS.items():  # parts written before the crowd metrics existed
                if c not in part.columns:
                    part[c] = part["outcome"] == {"collision": "collision", "timeout": "max_steps"}[c] if c in ("collision", "timeout") else v
            frames.append(part)
        if not frames:
            return _frame([], [])
        df = pd.concat(frames, ignore_index=True)
        dup = df["key"].duplicated()
        if dup.any():
            raise SweepError(f"{self.path}: {int(dup.sum())} rows are stored twice (two sweeps wrote into one directory?)")
        # Parts arrive in any order: sort by scenario name, then key, for a deterministic frame.
        return _typed(df.sort_values(["scenario", "key"], kind="stable", ignore_index=True))

    def write(self, df: pd.DataFrame, schema: Any) -> None:
        pa = _need("pyarrow")
        pq = _need("pyarrow.parquet")
        name = f"part-{time.strftime('%Y%m%d%H%M%S')}-{uuid.uuid4().hex[:12]}.parquet"
        tmp = self.path / f".{name}.tmp"
        pq.write_table(pa.Table.from_pandas(df, schema=schema, preserve_index=False), tmp)
        os.replace(tmp, self.path / name)


def _typed(df: pd.DataFrame) -> pd.DataFrame:
    for c, t in COLUMNS.items():
        if c in df:
            df[c] = df[c].astype(object if t == "str" else t)
    return df


def _frame(rows: list[dict[str, Any]], params: Sequence[str]) -> pd.DataFrame:
    pd = _need("pandas")
    df = pd.DataFrame(rows, columns=[*COLUMNS, *params])
    return _typed(df)


def _schema(params: Mapping[str, Any]) -> Any:
    pa = _need("pyarrow")
    kinds = {"str": pa.string(), "Int64": pa.int64(), "int64": pa.int64(), "float64": pa.float64(), "bool": pa.bool_()}
    fields = [pa.field(c, kinds[t]) for c, t in COLUMNS.items()]
    for name, values in params.items():
        types = {type(v) for v in values if v is not None}
        t = pa.bool_() if types == {bool} else pa.int64() if types == {int} else pa.float64() if types == {float} else pa.string()
        fields.append(pa.field(name, t))
    return pa.schema(fields)


def read_sweep(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Every row stored in a sweep's ``out`` directory (or one Parquet file of sweep rows).

    Rows are sorted by scenario name, then key (the parts of a directory arrive in any order).

    Parameters
    ----------
    path : path
        What was passed as ``sweep(..., out=path)``, or a single Parquet file exported from one
        (``read_sweep(out).to_parquet("all.parquet")``).

    Raises
    ------
    SweepError
        When ``path`` is not a sweep directory or a part is corrupt.

    >>> import tempfile
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from aahp.random_maps import random_scenarios
    >>> d = tempfile.mkdtemp() + "/runs.parquet"
    >>> with ThreadPoolExecutor(1) as ex:
    ...     _ = sweep(random_scenarios("boxes", 2), "aahp", executor=ex, progress=False, out=d)
    >>> sorted(read_sweep(d)["scenario"])
    ['boxes-0000', 'boxes-0001']
    """
    p = Path(path)
    if p.is_file():
        pq = _need("pyarrow.parquet")
        try:
            t = pq.read_table(p)
        except Exception as e:
            raise SweepError(f"{p}: not a readable Parquet file ({e})") from None
        missing = [c for c in COLUMNS if c not in t.column_names]
        if missing:
            raise SweepError(f"{p}: not a table of sweep rows (no column(s) {', '.join(missing)})")
        return _typed(t.to_pandas())
    return _Store(p, create=False).read()


# ---- the sweep --------------------------------------------------------------------------------------


def _died(e: BaseException) -> bool:
    """Whether a batch failed because its worker died (not because an episode raised)."""
    return isinstance(e, (cf.BrokenExecutor, cf.CancelledError)) or type(e).__name__ == "KilledWorker"


def _capacity(executor: cf.Executor) -> int:
    n = getattr(executor, "_max_workers", None)
    if isinstance(n, int) and n > 0:
        return n
    client = getattr(executor, "_client", None)  # dask.distributed's ClientExecutor
    if client is not None:
        try:
            return max(1, int(sum(client.nthreads().values())))
        except Exception:  # pragma: no cover - a client without workers yet
            pass
    return os.cpu_count() or 1


def local_executor(workers: int | None = None) -> cf.ProcessPoolExecutor:
    """The default executor of :func:`sweep`: ``workers`` local processes (default: one per core),
    started with ``forkserver`` (``spawn`` where that is missing): no fork of a process that runs
    threads (pyarrow, tqdm, a Dask client), so a script needs the ``if __name__ == "__main__":``
    guard, as on macOS and Windows.

    >>> with local_executor(1) as ex:
    ...     ex.submit(abs, -2).result()
    2
    """
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
    return cf.ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1, mp_context=ctx)


def _batches(tasks: list[tuple[int, int, int]], size: int) -> list[list[tuple[int, int, int]]]:
    """Greedy batches of whole scenarios (a scenario with more than ``size`` episodes is split)."""
    out: list[list[tuple[int, int, int]]] = []
    cur: list[tuple[int, int, int]] = []
    i = 0
    while i < len(tasks):
        j = i
        while j < len(tasks) and tasks[j][1] == tasks[i][1]:
            j += 1
        group = tasks[i:j]
        if cur and len(cur) + len(group) > size:
            out.append(cur)
            cur = []
        while len(group) > size:
            out.append(group[:size])
            group = group[size:]
        cur += group
        i = j
    if cur:
        out.append(cur)
    return out


class _Run:
    """The scheduling loop of one sweep: batches in flight, retries, rows as they arrive."""

    def __init__(
        self,
        scs: list[Scenario],
        entries: list[_Entry],
        static: list[dict[str, Any]],
        store: _Store | None,
        schema: Any,
        params: list[str],
        executor: cf.Executor | None,
    ) -> None:
        self.scs, self.entries, self.static = scs, entries, static
        self.store, self.schema, self.params = store, schema, params
        self.inflight: dict[cf.Future[Any], tuple[list[tuple[int, int, int]], int]] = {}
        self.own = executor is None  # whether this sweep shuts the executor down
        self.ex: cf.Executor = local_executor() if executor is None else executor
        self.cap = _capacity(self.ex)
        self.run_id = uuid.uuid4().hex

    def payload(self, batch: list[tuple[int, int, int]], attempt: int) -> _Batch:
        sis = list(dict.fromkeys(si for _, si, _ in batch))
        pis = list(dict.fromkeys(pi for _, _, pi in batch))
        return _Batch(
            [self.scs[si] for si in sis],
            [self.entries[pi].planner for pi in pis],
            [(t, sis.index(si), pis.index(pi)) for t, si, pi in batch],
            f"{self.run_id}/{attempt}",
        )

    def submit(self, batch: list[tuple[int, int, int]], attempt: int) -> None:
        try:
            fut = self.ex.submit(_run_batch, self.payload(batch, attempt))
        except cf.BrokenExecutor:
            if not isinstance(self.ex, cf.ProcessPoolExecutor):
                raise SweepError(f"the executor is broken ({type(self.ex).__name__}); finished batches are stored") from None
            # A process pool breaks for good when a worker dies: continue on a fresh one.
            if not self.own:
                import warnings

                warnings.warn("aahp.sweep: a worker died and broke the process pool; continuing on a new one", stacklevel=4)
            if self.own:
                self.ex.shutdown(wait=False, cancel_futures=True)
            self.ex, self.own = local_executor(self.cap), True  # the new pool is ours to shut down
            fut = self.ex.submit(_run_batch, self.payload(batch, attempt))
        self.inflight[fut] = (batch, attempt)

    def execute(self, tasks: list[tuple[int, int, int]], batch_size: int | None, bar: Any) -> tuple[dict[int, dict[str, Any]], int]:
        size = batch_size or max(1, min(64, math.ceil(len(tasks) / (8 * self.cap))))
        results: dict[int, dict[str, Any]] = {}
        pending = deque(_batches(tasks, size))
        retry: deque[list[tuple[int, int, int]]] = deque()
        failed = 0
        try:
            while pending or retry or self.inflight:
                if retry:
                    if not self.inflight:  # a second attempt runs alone, so a crash is its own
                        self.submit(retry.popleft(), 2)
                else:
                    while pending and len(self.inflight) < 2 * self.cap:
                        self.submit(pending.popleft(), 1)
                done, _ = cf.wait(list(self.inflight), return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    batch, attempt = self.inflight.pop(fut)
                    try:
                        rows = fut.result()
                    except BaseException as e:
                        if not _died(e):
                            raise
                        if attempt == 1:
                            retry.extend([t] for t in batch)
                            continue
                        reason = f"worker died twice running this episode ({type(e).__name__}: {e})"
                        for t, _, _ in batch:
                            results[t] = {**self.static[t], **_error(reason), **_astar_nan()}
                        failed += len(batch)
                        bar.update(len(batch))
                        bar.set_postfix(failed=failed)
                        continue
                    new = [{**self.static[t], **m} for t, m in rows]
                    for (t, _), row in zip(rows, new):
                        results[t] = row
                    if self.store is not None:
                        self.store.write(_frame(new, self.params), self.schema)
                    bar.update(len(rows))
        except BaseException:
            for fut in self.inflight:
                fut.cancel()
            if self.own:
                self.ex.shutdown(wait=False, cancel_futures=True)
            raise
        if self.own:
            self.ex.shutdown()
        return results, failed


def sweep(
    scenarios: Iterable[Scenario],
    planners: PlannerSpec | Iterable[PlannerSpec] = ("aahp",),
    executor: cf.Executor | None = None,
    progress: bool = True,
    out: str | os.PathLike[str] | None = None,
    *,
    batch_size: int | None = None,
) -> pd.DataFrame:
    """Run every (scenario, planner) episode and return one row per pair.

    Parameters
    ----------
    scenarios : iterable of Scenario
        The maps; each must have a distinct :func:`scenario_key`.
    planners : planner spec or iterable of them
        Each one a name (``"aahp"``, ``"ahp"``, ``"apf"``, a paper row such as ``"AHP with W_obj3"``,
        or ``"paper"`` for the paper's seven planner rows), a planner object
        (``aahp.AHP(weights=(0.5, 0.3, 0.2))``), or a ``(label, planner)`` pair. The ``planner``
        column holds the label (the planner's ``name`` unless given). **Parameter sweeps:** a
        dataclass field that differs among the planners of one class becomes a column of that name
        (nested dataclasses as ``"local_costs.rot_offset"``), and planners sharing a label are
        labelled by the values that differ, e.g. ``"AAHP (lookahead=6.0)"``.
    executor : concurrent.futures.Executor, optional
        Where batches run: any executor, e.g. ``dask.distributed.Client(address).get_executor()``.
        Default: local processes, one per core (shut down at the end). A given executor is left
        running.
    progress : bool
        Show a tqdm bar on stderr.
    out : path, optional
        A directory (conventionally ``"runs.parquet"``) where rows are written as batches finish;
        created if missing. A rerun with the same ``out`` runs only the pairs not stored there.
    batch_size : int, optional
        Episodes per batch (default: up to 64, fewer when that leaves under eight batches per
        worker).

    Returns
    -------
    pandas.DataFrame
        One row per (scenario, planner) in input order (scenarios, then planners), with the
        :data:`COLUMNS` and the swept parameters. ``df.attrs`` holds ``ran`` (episodes run now),
        ``stored`` (rows read from ``out``) and ``failed`` (rows whose worker died twice).

    Raises
    ------
    UnknownMethodError
        For an unknown planner name (the message lists the known ones).
    SweepError
        For an ``out`` that is not a sweep directory or is corrupt, or two scenarios with one key.
    """
    pd = _need("pandas")
    tqdm = _need("tqdm").tqdm
    entries = _entries(planners)
    scs = list(scenarios)
    for i, sc in enumerate(scs):
        if not isinstance(sc, Scenario):
            raise _aahp.ScenarioError(f"scenarios[{i}]: expected an aahp.Scenario, got {type(sc).__name__}")
    skeys = [scenario_key(sc) for sc in scs]
    if len(set(skeys)) != len(skeys):
        dup = next(k for k in skeys if skeys.count(k) > 1)
        raise SweepError(f"scenarios: {dup.split('#')[0]!r} appears twice with the same content (key {dup})")
    param_names = list(entries[0].params) if entries else []
    schema = _schema({k: [e.params[k] for e in entries] for k in param_names}) if out is not None else None

    # Static columns of every row, and what is already stored.
    static: list[dict[str, Any]] = []
    for si, sc in enumerate(scs):
        kind, seed = parse_name(sc.name)
        for e in entries:
            static.append(
                {"key": f"{skeys[si]}|{e.key}", "scenario": sc.name, "scenario_key": skeys[si], "kind": kind, "seed": seed,
                 "planner": e.label, "planner_key": e.key, **e.params}
            )
    store = _Store(out, create=True) if out is not None else None
    stored = store.read() if store is not None else _frame([], [])
    have = set(stored["key"])
    np_ = len(entries)
    tasks = [(t, t // np_, t % np_) for t, row in enumerate(static) if row["key"] not in have]

    if batch_size is not None and (isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1):
        raise _aahp.InvalidValueError(f"batch_size must be an integer >= 1, got {batch_size!r}")
    results: dict[int, dict[str, Any]] = {}
    failed = 0
    if tasks:
        run = _Run(scs, entries, static, store, schema, param_names, executor)
        with tqdm(total=len(tasks), unit="ep", desc="sweep", file=sys.stderr, disable=not progress, dynamic_ncols=True) as bar:
            results, failed = run.execute(tasks, batch_size, bar)

    keys = [row["key"] for row in static]
    fresh = _frame([results[t] for t in sorted(results)], param_names)
    old = stored[stored["key"].isin(set(keys))]
    df = pd.concat([old, fresh], ignore_index=True) if len(old) else fresh
    order = {k: i for i, k in enumerate(keys)}
    df = df.iloc[np.argsort(df["key"].map(order).to_numpy(), kind="stable")].reset_index(drop=True)
    df = _typed(df[[*COLUMNS, *param_names, *[c for c in df.columns if c not in COLUMNS and c not in param_names]]])
    df.attrs.update(ran=len(tasks) - failed, stored=len(old), failed=failed)
    return df


def _astar_nan() -> dict[str, float]:
    return {"astar_length": math.nan, "astar_shortcut_length": math.nan}
