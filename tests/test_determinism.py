"""The golden episodes do not depend on the CPU kernels numpy and OpenBLAS pick (issue 15).

Issue 15: ``corridor_crossing / APF`` gave another trajectory on another machine of the same kind
(AVX-512): the scan tracker and the replanner computed the numbers their decisions use with numpy,
whose SIMD kernels (sin/cos, reductions whose order follows the vector width) and OpenBLAS/LAPACK
kernels are chosen per CPU at run time. Those numbers now come from the core (plain ``f64``
arithmetic in a fixed order). This test re-runs every golden episode in a subprocess with numpy's
dispatched SIMD extensions disabled (``NPY_DISABLE_CPU_FEATURES``, set before numpy is imported;
only the features numpy reports as dispatched *and* found on this CPU can be disabled) and with
OpenBLAS forced onto another kernel set (``OPENBLAS_CORETYPE``; the machine's own setting is left
alone in this process), and requires exactly the entries of ``tests/data/golden.json`` and of the
unrestricted run.
"""

from __future__ import annotations

import functools
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent

#: Prints the golden content of this process as JSON (``test_golden.current()``), and which of
#: numpy's dispatched SIMD extensions it runs with.
SCRIPT = f"""
import json, sys
sys.path.insert(0, {str(HERE)!r})
from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
import test_golden
on = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
print(json.dumps({{"simd": on, "golden": test_golden.current()}}, sort_keys=True))
"""

#: An OpenBLAS kernel set every x86-64 CPU that runs the tests can run (SSE4.2, no AVX).
OTHER_CORETYPE = "Nehalem"


def dispatched_features() -> list[str]:
    """numpy's SIMD extensions that are dispatched at run time and found on this CPU: the ones
    ``NPY_DISABLE_CPU_FEATURES`` can disable (numpy refuses the others)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]


def _run(env: dict[str, str]) -> dict[str, Any]:
    full = {**os.environ, **env}
    proc = subprocess.run([sys.executable, "-c", SCRIPT], env=full, capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, f"subprocess with {env} failed:\n{proc.stderr[-3000:]}"
    out: dict[str, Any] = json.loads(proc.stdout.strip().splitlines()[-1])
    return out


@functools.lru_cache(maxsize=None)
def unrestricted() -> dict[str, Any]:
    return _run({})


@functools.lru_cache(maxsize=None)
def restricted() -> dict[str, Any]:
    feats = dispatched_features()
    env = {"NPY_DISABLE_CPU_FEATURES": " ".join(feats)} if feats else {}
    env["OPENBLAS_CORETYPE"] = OTHER_CORETYPE
    return _run(env)


def _golden() -> dict[str, Any]:
    data: dict[str, Any] = json.loads((HERE / "data" / "golden.json").read_text(encoding="utf-8"))
    return data


def _diff(a: dict[str, Any], b: dict[str, Any]) -> list[str]:
    names = sorted(set(a) | set(b))
    return [f"{n} / {m}" for n in names if not n.startswith("_")
            for m in sorted(set(a.get(n, {})) | set(b.get(n, {}))) if a.get(n, {}).get(m) != b.get(n, {}).get(m)]


def test_the_subprocess_really_runs_without_numpys_simd_extensions() -> None:
    feats = dispatched_features()
    if not feats:
        pytest.skip("numpy dispatches no SIMD extension on this CPU: nothing to disable")
    assert unrestricted()["simd"] == feats
    assert restricted()["simd"] == [], restricted()["simd"]


def test_golden_episodes_do_not_depend_on_numpys_simd_or_openblas_kernels() -> None:
    got = restricted()["golden"]
    assert not _diff(got, _golden()), f"differ from golden.json without SIMD/with {OTHER_CORETYPE}: {_diff(got, _golden())}"
    assert not _diff(got, unrestricted()["golden"]), f"differ from the unrestricted run: {_diff(got, unrestricted()['golden'])}"


def test_the_comparison_sees_a_difference() -> None:
    # The check above must be able to fail.
    g = _golden()
    changed = json.loads(json.dumps(g))
    changed["corridor_crossing"]["APF"]["sha256"] = "0" * 64
    assert _diff(changed, g) == ["corridor_crossing / APF"]
    assert np.isfinite(len(g))
