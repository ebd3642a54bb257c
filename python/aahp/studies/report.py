"""Tables of results in the shape of the paper's Tables 1-3 (text, CSV, JSON, Markdown).

>>> import aahp
>>> sc = aahp.scenario("four_obstacles")
>>> print(format_table(aahp.compare(sc, methods=["A* Path"]), fmt="csv").splitlines()[0])
method,outcome,distance_m,heading_change_rad_per_step,mean_safety,steps
"""

from __future__ import annotations

import io
import json
import math
from typing import Any, Mapping

from aahp import _aahp
from aahp.sim import Result

FORMATS = ("table", "csv", "json", "markdown")
_COLS = ("method", "outcome", "distance_m", "heading_change_rad_per_step", "mean_safety", "steps")


def _rows(results: Mapping[str, Result], paper: Mapping[str, Any] | None) -> list[dict[str, Any]]:
    rows = []
    for name, r in results.items():
        row: dict[str, Any] = {
            "method": name,
            "outcome": r.outcome,
            "distance_m": r.distance if r.success else None,
            "heading_change_rad_per_step": None if math.isnan(r.mean_heading_change) else r.mean_heading_change,
            "mean_safety": None if math.isnan(r.mean_safety) else r.mean_safety,
            "steps": r.steps,
        }
        if paper:
            ref = paper.get(name)
            row["paper_distance_m"] = ref[0] if ref else None
            row["paper_heading_change"] = ref[1] if ref and len(ref) > 1 else None
            row["paper_safety"] = ref[2] if ref and len(ref) > 2 else None
        rows.append(row)
    return rows


def _fmt(v: Any, digits: int) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def format_table(results: Mapping[str, Result], fmt: str = "table", paper: Mapping[str, Any] | None = None) -> str:
    """Render ``compare``'s results.

    Parameters
    ----------
    results : mapping of method name to Result
    fmt : {"table", "csv", "json", "markdown"}
    paper : mapping, optional
        The paper's rows ``{method: (distance, heading change, safety)}`` to show alongside
        (a scenario's ``paper`` field).

    A failed episode shows its outcome and no distance, as the paper's "Fail".
    """
    if fmt not in FORMATS:
        raise _aahp.UnknownMethodError(f"unknown format {fmt!r}; known: {', '.join(FORMATS)}")
    rows = _rows(results, paper)
    cols = list(rows[0]) if rows else list(_COLS)
    if fmt == "json":
        return json.dumps(rows, indent=2)
    if fmt == "csv":
        buf = io.StringIO()
        buf.write(",".join(cols) + "\n")
        for row in rows:
            buf.write(",".join("" if row[c] is None else str(row[c]) for c in cols) + "\n")
        return buf.getvalue()
    headers = {
        "method": "Method",
        "outcome": "Outcome",
        "distance_m": "Distance (m)",
        "heading_change_rad_per_step": "Δ angle/step (rad)",
        "mean_safety": "Avg safety",
        "steps": "Steps",
        "paper_distance_m": "Paper dist (m)",
        "paper_heading_change": "Paper Δ angle",
        "paper_safety": "Paper safety",
    }
    digits = {"distance_m": 2, "paper_distance_m": 2, "mean_safety": 4, "paper_safety": 4}
    cells = [[headers[c] for c in cols]] + [[_fmt(row[c], digits.get(c, 4)) for c in cols] for row in rows]
    if fmt == "markdown":
        lines = ["| " + " | ".join(cells[0]) + " |", "|" + "|".join("---" for _ in cols) + "|"]
        lines += ["| " + " | ".join(r) + " |" for r in cells[1:]]
        return "\n".join(lines) + "\n"
    widths = [max(len(r[i]) for r in cells) for i in range(len(cols))]
    out = []
    for k, r in enumerate(cells):
        out.append("  ".join(v.ljust(widths[i]) if i == 0 else v.rjust(widths[i]) for i, v in enumerate(r)))
        if k == 0:
            out.append("  ".join("-" * w for w in widths))
    return "\n".join(out) + "\n"


__all__ = ["FORMATS", "format_table"]
