"""The paper's claims (SPEC sec. 7) as checks, and as statistics over a sweep.

:func:`check` evaluates every claim on one table of the paper's rows (``aahp.compare``'s output,
or any mapping from row name to objects with ``success``, ``distance``, ``mean_heading_change``,
``mean_safety`` and ``steps``); it is shared by the tests on the shipped maps, the scenario design
search and the random-map study. :func:`check_sweep` applies it to every scenario of an
``aahp.sweep`` frame, and :func:`claim_rates` turns that into "holds on X% of N maps" with a 95%
Wilson interval per kind.

A claim applies to a map only when its rows are there: the AHP comparisons (claims 4, 5) need a
successful conventional AHP row, claim 7 needs APF to succeed, claim 8 needs all three
conventional AHP rows to succeed. On the shipped maps claim 6 also says that APF fails in
``nine_obstacles``; that part is a test of its own (``tests/test_claims.py``), not a rate.

>>> from types import SimpleNamespace as Row
>>> t = {"AAHP": Row(success=True, distance=101.0, mean_heading_change=0.1, mean_safety=0.5, steps=50),
...      "A* Path": Row(success=True, distance=100.0, mean_heading_change=float("nan"),
...                     mean_safety=float("nan"), steps=70)}
>>> check(t)
{'claim1': True, 'claim2': True}
>>> [round(x, 4) for x in wilson(5, 10)]
[0.2366, 0.7634]
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Mapping, Protocol, Sequence

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "AHP_ROWS",
    "CLAIMS",
    "METRICS",
    "NEEDS",
    "PAPER_ROWS",
    "check",
    "check_sweep",
    "claim_line",
    "claim_rates",
    "format_study",
    "planner_order",
    "ratio",
    "summarize",
    "wilson",
]

AHP_ROWS = ("AHP with W_obj1", "AHP with W_obj2", "AHP with W_obj3")
_FAMILY = (*AHP_ROWS, "AAHP without A*", "AAHP")

#: Each claim, as one line.
CLAIMS: dict[str, str] = {
    "claim1": "AAHP reaches the goal",
    "claim2": "AAHP within 3% of the A* grid path",
    "claim3": "AAHP shorter than AAHP without A*",
    "claim4": "AAHP <= 1.03 x best conventional AHP",
    "claim5": "AAHP heading change <= 1.2 x smoothest AHP",
    "claim6": "APF heading change > 5 x AHP family",
    "claim7": "APF with A* shorter than APF (where APF succeeds)",
    "claim8a": "W_obj3 shortest among AHP rows",
    "claim8b": "W_obj1 safest among AHP rows",
}

#: The paper rows each claim compares ("A* Path" is the A* grid length of the scenario).
NEEDS: dict[str, tuple[str, ...]] = {
    "claim1": ("AAHP",),
    "claim2": ("AAHP", "A* Path"),
    "claim3": ("AAHP", "AAHP without A*"),
    "claim4": ("AAHP", *AHP_ROWS),
    "claim5": ("AAHP", *AHP_ROWS),
    "claim6": ("APF", *_FAMILY),
    "claim7": ("APF", "APF with A*"),
    "claim8a": AHP_ROWS,
    "claim8b": AHP_ROWS,
}


class RowLike(Protocol):
    """What :func:`check` reads of a row (``aahp.Result`` has all of it)."""

    @property
    def success(self) -> bool: ...
    @property
    def distance(self) -> float: ...
    @property
    def mean_heading_change(self) -> float: ...
    @property
    def mean_safety(self) -> float: ...
    @property
    def steps(self) -> int: ...


def check(t: Mapping[str, RowLike]) -> dict[str, bool | None]:
    """Claim name -> holds, for every claim whose rows (:data:`NEEDS`) are all in ``t``.

    ``None`` where the claim does not apply to this table (claims 4 and 5 without a successful
    conventional AHP row, claim 7 where APF fails, claim 8 unless all three AHP rows succeed).

    Parameters
    ----------
    t : mapping
        Paper row name (``"AAHP"``, ``"A* Path"``, ...) to a result.

    >>> import aahp
    >>> table = aahp.compare(aahp.scenario("four_obstacles"))
    >>> all(check(table).values())
    True
    """
    have = {c for c, rows in NEEDS.items() if all(r in t for r in rows)}
    out: dict[str, bool | None] = {}
    a = t.get("AAHP")
    ok = [m for m in AHP_ROWS if m in t and t[m].success]
    if "claim1" in have:
        out["claim1"] = bool(a.success)  # type: ignore[union-attr]
    if "claim2" in have:
        out["claim2"] = bool(a.success and abs(a.distance / t["A* Path"].distance - 1) <= 0.03)  # type: ignore[union-attr]
    if "claim3" in have:
        no = t["AAHP without A*"]
        out["claim3"] = bool(a.success and (not no.success or a.distance < no.distance))  # type: ignore[union-attr]
    if "claim4" in have:
        out["claim4"] = bool(a.success and a.distance <= 1.03 * min(t[m].distance for m in ok)) if ok else None  # type: ignore[union-attr]
    if "claim5" in have:
        out["claim5"] = (
            bool(a.success and a.mean_heading_change <= 1.2 * min(t[m].mean_heading_change for m in ok))  # type: ignore[union-attr]
            if ok
            else None
        )
    if "claim6" in have:
        fam = [m for m in _FAMILY if t[m].steps > 0]
        out["claim6"] = bool(t["APF"].mean_heading_change > 5 * max(t[m].mean_heading_change for m in fam)) if fam else None
    if "claim7" in have:
        apf, apfa = t["APF"], t["APF with A*"]
        out["claim7"] = bool(apfa.success and apfa.distance < apf.distance) if apf.success else None
    if "claim8a" in have:
        out["claim8a"] = (min(AHP_ROWS, key=lambda m: t[m].distance) == "AHP with W_obj3") if len(ok) == 3 else None
    if "claim8b" in have:
        out["claim8b"] = (max(AHP_ROWS, key=lambda m: t[m].mean_safety) == "AHP with W_obj1") if len(ok) == 3 else None
    return out


def ratio(t: Mapping[str, RowLike], method: str) -> float:
    """Distance of ``method`` over the A* grid path length (NaN when it failed).

    >>> from types import SimpleNamespace as Row
    >>> ratio({"AAHP": Row(success=True, distance=99.0), "A* Path": Row(success=True, distance=100.0)}, "AAHP")
    0.99
    """
    r = t[method]
    return r.distance / t["A* Path"].distance if r.success else math.nan


def wilson(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval of a proportion ``k / n`` (95% for the default ``z``).

    Unlike the normal approximation it stays inside [0, 1] and is informative at 0 or n
    successes; ``(nan, nan)`` for ``n = 0``.

    >>> [round(x, 4) for x in wilson(0, 10)]
    [0.0, 0.2775]
    """
    if n <= 0:
        return (math.nan, math.nan)
    p = k / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    # At k = 0 and k = n a bound is exactly 0 or 1; say so rather than leave a rounding error.
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return (lo, hi)


class _Row:
    __slots__ = ("success", "distance", "mean_heading_change", "mean_safety", "steps")

    def __init__(self, success: bool, distance: float, mean_heading_change: float, mean_safety: float, steps: int) -> None:
        self.success = success
        self.distance = distance
        self.mean_heading_change = mean_heading_change
        self.mean_safety = mean_safety
        self.steps = steps


def check_sweep(df: pd.DataFrame) -> pd.DataFrame:
    """Every claim on every scenario of an ``aahp.sweep`` frame.

    Rows are the sweep's scenarios (``scenario_key``, ``scenario``, ``kind``); one column per claim
    whose rows the sweep ran (see :data:`NEEDS`), holding ``True``, ``False`` or ``None`` (does
    not apply). A scenario where a needed row ended in ``"error"``, or whose goal is unreachable
    on the A* grid, gets ``None`` for every claim that needs it.

    >>> import pandas as pd
    >>> rows = [dict(scenario_key="a", scenario="a", kind="k", planner="AAHP", outcome="reached",
    ...              distance=102.0, mean_heading_change=0.1, mean_safety=0.5, steps=50, astar_length=100.0)]
    >>> check_sweep(pd.DataFrame(rows))[["scenario", "claim1", "claim2"]].to_dict("records")
    [{'scenario': 'a', 'claim1': True, 'claim2': True}]
    """
    import pandas as pd

    planners = set(df["planner"]) if len(df) else set()
    runnable = [c for c, rows in NEEDS.items() if all(r == "A* Path" or r in planners for r in rows)]
    out: list[dict[str, Any]] = []
    for key, g in df.groupby("scenario_key", sort=False):
        first = g.iloc[0]
        t: dict[str, _Row] = {}
        errors: set[str] = set()
        for rec in g.itertuples(index=False):
            if rec.outcome == "error":
                errors.add(str(rec.planner))
                continue
            t[str(rec.planner)] = _Row(
                rec.outcome == "reached", float(rec.distance), float(rec.mean_heading_change), float(rec.mean_safety), int(rec.steps)
            )
        astar = float(first["astar_length"])
        if math.isfinite(astar):
            t["A* Path"] = _Row(True, astar, math.nan, math.nan, 0)
        holds = check(t)
        row: dict[str, Any] = {"scenario_key": key, "scenario": first["scenario"], "kind": first["kind"]}
        for c in runnable:
            row[c] = holds.get(c) if not (errors & set(NEEDS[c])) else None
        out.append(row)
    cols = ["scenario_key", "scenario", "kind", *runnable]
    return pd.DataFrame(out, columns=cols)


def claim_rates(df: pd.DataFrame) -> pd.DataFrame:
    """"Holds on X% of N maps" per kind and claim, with the 95% Wilson interval.

    Columns: ``kind``, ``claim``, ``text``, ``holds`` (maps where it holds), ``n`` (maps where it
    applies), ``rate``, ``lo``, ``hi`` and ``needs`` (the paper rows the sweep lacks for this
    claim, comma-separated; empty when it could be checked). Kinds in order of first appearance,
    claims in the paper's order.

    >>> import pandas as pd
    >>> rows = [dict(scenario_key=str(i), scenario=str(i), kind="k", planner="AAHP",
    ...              outcome="reached" if i < 3 else "stuck", distance=1.0, mean_heading_change=0.1,
    ...              mean_safety=0.5, steps=5, astar_length=1.0) for i in range(4)]
    >>> r = claim_rates(pd.DataFrame(rows)).set_index("claim")
    >>> int(r.loc["claim1", "holds"]), int(r.loc["claim1", "n"]), r.loc["claim3", "needs"]
    (3, 4, 'AAHP without A*')
    """
    import pandas as pd

    per = check_sweep(df)
    planners = set(df["planner"]) if len(df) else set()
    out: list[dict[str, Any]] = []
    for kind in dict.fromkeys(per["kind"]):
        g = per[per["kind"] == kind]
        for c, text in CLAIMS.items():
            missing = [r for r in NEEDS[c] if r != "A* Path" and r not in planners]
            if missing:
                out.append(dict(kind=kind, claim=c, text=text, holds=0, n=0, rate=math.nan, lo=math.nan, hi=math.nan, needs=", ".join(missing)))
                continue
            v = [x for x in g[c] if x is not None and not (isinstance(x, float) and math.isnan(x))]
            k, n = sum(bool(x) for x in v), len(v)
            lo, hi = wilson(k, n)
            out.append(dict(kind=kind, claim=c, text=text, holds=k, n=n, rate=k / n if n else math.nan, lo=lo, hi=hi, needs=""))
    return pd.DataFrame(out, columns=["kind", "claim", "text", "holds", "n", "rate", "lo", "hi", "needs"])


# ---- the study report ---------------------------------------------------------------------------------

#: Metrics summarised per planner: column -> (header, scale). Medians over reached episodes.
METRICS: dict[str, tuple[str, float]] = {
    "distance": ("distance (m)", 1.0),
    "length_ratio": ("length / A*", 1.0),
    "mean_heading_change": ("heading change (rad/step)", 1.0),
    "mean_safety": ("safety", 1.0),
    "steps": ("steps", 1.0),
    "collisions": ("collisions", 1.0),
    "min_clearance": ("min clearance (m)", 1.0),
    "time": ("time (s)", 1.0),
    "replans": ("replans", 1.0),
    "time_per_step": ("us/step", 1e6),
    "planning_time": ("planning (ms)", 1e3),
}


#: The paper's planner rows, in its tables' order.
PAPER_ROWS = (*AHP_ROWS, "APF", "APF with A*", "AAHP without A*", "AAHP")


def planner_order(df: pd.DataFrame) -> list[str]:
    """The planners of a sweep frame: the paper's rows in its order, then the others as they appear.

    >>> import pandas as pd
    >>> planner_order(pd.DataFrame({"planner": ["mine", "AAHP", "APF", "AAHP"]}))
    ['APF', 'AAHP', 'mine']
    """
    seen = list(dict.fromkeys(df["planner"]))
    return [p for p in PAPER_ROWS if p in seen] + [p for p in seen if p not in PAPER_ROWS]


def summarize(df: pd.DataFrame) -> pd.DataFrame:
    """Per kind and planner: episodes, errors, success rate and the median of every metric over
    the reached episodes (``length_ratio`` is distance over the A* grid length).

    >>> import pandas as pd
    >>> rows = [dict(kind="k", planner="AAHP", outcome=o, distance=d, astar_length=10.0, mean_heading_change=0.1,
    ...              mean_safety=0.5, steps=5, collisions=0, min_clearance=0.2, time=5.0, replans=0,
    ...              time_per_step=1e-5, planning_time=1e-3) for o, d in (("reached", 9.0), ("reached", 11.0), ("stuck", 3.0))]
    >>> s = summarize(pd.DataFrame(rows)).iloc[0]
    >>> int(s["episodes"]), round(float(s["success"]), 3), float(s["distance"]), float(s["length_ratio"])
    (3, 0.667, 10.0, 1.0)
    """
    import pandas as pd

    out = []
    groups = dict(tuple(df.groupby(["kind", "planner"], sort=False)))
    kinds, planners = list(dict.fromkeys(df["kind"])), planner_order(df)
    for kind, planner in ((k, p) for k in kinds for p in planners if (k, p) in groups):
        g = groups[(kind, planner)]
        ran = g[g["outcome"] != "error"]
        ok = ran[ran["outcome"] == "reached"].copy()
        ok["length_ratio"] = ok["distance"] / ok["astar_length"]
        row: dict[str, Any] = {
            "kind": kind,
            "planner": planner,
            "episodes": len(g),
            "errors": len(g) - len(ran),
            "success": (len(ok) / len(ran)) if len(ran) else math.nan,
        }
        for c in METRICS:
            v = pd.to_numeric(ok[c], errors="coerce") if c in ok else pd.Series(dtype=float)
            row[c] = float(v.median()) if v.notna().any() else math.nan
        out.append(row)
    return pd.DataFrame(out, columns=["kind", "planner", "episodes", "errors", "success", *METRICS])


def claim_line(r: Mapping[str, Any]) -> str:
    """One claim rate as text: ``"holds on X% of N maps (95% CI lo-hi%)"`` or why it is n/a.

    >>> claim_line(dict(holds=9, n=10, rate=0.9, lo=0.596, hi=0.982, needs=""))
    'holds on 90.0% of 10 maps (95% CI 59.6-98.2%)'
    """
    if r["needs"]:
        return f"n/a (needs {r['needs']})"
    if not r["n"]:
        return "n/a (applies to none of the maps)"
    return f"holds on {100 * r['rate']:.1f}% of {r['n']} maps (95% CI {100 * r['lo']:.1f}-{100 * r['hi']:.1f}%)"


def _cell(v: Any) -> str:
    if isinstance(v, float):
        if math.isnan(v):
            return "-"
        return f"{v:.4g}" if abs(v) < 1e4 else f"{v:.0f}"
    return str(v)


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]], fmt: str) -> list[str]:
    cells = [[_cell(v) for v in r] for r in rows]
    if fmt == "markdown":
        return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header), *("| " + " | ".join(r) + " |" for r in cells)]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(header)]
    line = lambda r: "  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))  # noqa: E731
    return [line(header), *(line(r) for r in cells)]


def format_study(df: pd.DataFrame, fmt: str = "text") -> str:
    """The study report of a sweep frame: every claim per kind as "holds on X% of N maps (95%
    CI)", then the medians of every metric per planner.

    Parameters
    ----------
    df : pandas.DataFrame
        ``aahp.sweep``'s result, or ``aahp.read_sweep(out)``.
    fmt : {"text", "markdown"}
    """
    if fmt not in ("text", "markdown"):
        raise ValueError(f"fmt must be 'text' or 'markdown', got {fmt!r}")
    md = fmt == "markdown"
    kinds = list(dict.fromkeys(df["kind"]))
    planners = planner_order(df)
    n_maps = df["scenario_key"].nunique()
    errors = int((df["outcome"] == "error").sum())
    out = [
        f"{len(df)} episodes on {n_maps} maps; kinds: "
        + ", ".join(f"{k} ({df.loc[df['kind'] == k, 'scenario_key'].nunique()})" for k in kinds)
        + f"; planners: {', '.join(planners)}; {errors} errors.",
        "",
        ("## " if md else "") + "Claims (SPEC sec. 7): share of maps where each holds, with the 95% Wilson interval",
        "",
    ]
    rates = claim_rates(df)
    if md:
        header = ["claim", *kinds]
        rows = []
        for c, text in CLAIMS.items():
            rows.append([f"{c}: {text}", *(claim_line(r) for r in rates[rates["claim"] == c].to_dict("records"))])
        out += _table(header, rows, "markdown")
    else:
        for kind in kinds:
            out.append(f"{kind}:")
            for r in rates[rates["kind"] == kind].to_dict("records"):
                out.append(f"  {r['claim']:8s} {r['text']}: {claim_line(r)}")
    s = summarize(df)
    out += ["", ("## " if md else "") + "Per planner: success rate, and medians over the reached episodes", ""]
    header = ["kind", "planner", "episodes", "errors", "success", *(h for h, _ in METRICS.values())]
    rows = [
        [r["kind"], r["planner"], r["episodes"], r["errors"], f"{100 * r['success']:.1f}%" if r["success"] == r["success"] else "-",
         *(r[c] * scale for c, (_, scale) in METRICS.items())]
        for r in s.to_dict("records")
    ]
    out += _table(header, rows, fmt)
    return "\n".join(out) + "\n"
