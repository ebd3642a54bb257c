"""The package's floors (``aahp._layout``): every module imports only from its own floor and the
floors below, and the flat paths of before the floors (``aahp.world``, ``aahp.planners``, ...)
still import, as the very modules at their homes.

The imports are read from the source with :mod:`ast` (every ``import`` statement, also those
inside functions and under ``TYPE_CHECKING``), so a module that reaches up fails here before it
can grow a cycle.
"""

from __future__ import annotations

import ast
import importlib
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

import aahp
from aahp._layout import FLOORS, MOVED, floor

PACKAGE = Path(aahp.__file__).resolve().parent
#: The package's front: it re-exports every floor, and nothing on a floor imports it.
FRONT = {"aahp", "aahp._layout"}


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imported(name: str, path: Path) -> set[str]:
    """The aahp modules (or, for ``from aahp import X`` of a name that is no module, ``aahp``)
    that module ``name`` imports."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.split(".")[0] == "aahp")
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            if source.split(".")[0] != "aahp":
                continue
            for a in node.names:
                sub = f"{source}.{a.name}"
                out.add(sub if sub in MODULES or sub in MOVED or sub == "aahp._aahp" else source)
    return out


def test_the_walk_sees_the_package() -> None:
    # A broken walk would check nothing.
    assert {"aahp.worlds.world", "aahp.nav.planners", "aahp.sim", "aahp.studies.sweep", "aahp.viz.plotting",
            "aahp.cli", "aahp.ros.planner_node"} <= set(MODULES)
    assert "aahp.worlds.world" in imported("aahp.nav.planners", MODULES["aahp.nav.planners"]) | imported(
        "aahp.nav.local", MODULES["aahp.nav.local"])


@pytest.mark.parametrize("name", sorted(set(MODULES) - FRONT))
def test_a_module_imports_only_its_own_floor_and_those_below(name: str) -> None:
    mine = floor(name)
    assert mine is not None, f"{name} is on no floor: add it to aahp._layout.FLOORS' packages"
    for target in sorted(imported(name, MODULES[name])):
        assert target not in MOVED, f"{name} imports the old path {target}: import {MOVED[target]}"
        if target in FRONT:
            assert mine == len(FLOORS) - 1, f"{name} (floor {mine}) imports the package's front {target}"
            continue
        theirs = floor(target)
        assert theirs is not None, f"{name} imports {target}, which is on no floor"
        assert theirs <= mine, f"{name} (floor {mine}) reaches up to {target} (floor {theirs})"


def test_every_file_of_the_package_is_a_module_on_a_floor_or_the_front() -> None:
    lost = sorted(n for n in MODULES if n not in FRONT and floor(n) is None)
    assert not lost, lost
    # The old paths are aliases, not files: the tree shows where each module lives.
    assert not [old for old in MOVED if old in MODULES]


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_path_is_the_module_at_its_home(old: str) -> None:
    module = importlib.import_module(old)
    home = importlib.import_module(MOVED[old])
    assert module is home and sys.modules[old] is home
    assert module.__name__ == MOVED[old] and module.__spec__.name == MOVED[old]
    public = getattr(home, "__all__", [n for n in vars(home) if not n.startswith("_")])
    for n in public:
        assert getattr(module, n) is getattr(home, n)
    # An attribute of the package under the old name is that module, unless the package binds the
    # name to something else (aahp.scenario and aahp.sweep are the functions, as before).
    short = old.rpartition(".")[2]
    bound = getattr(aahp, short)
    assert bound is home or (short in aahp.__all__ and callable(bound) and bound is getattr(home, short))


def test_the_old_paths_work_in_a_fresh_interpreter_before_anything_else() -> None:
    """Each old path imported first (before its home), by ``import`` and by ``from ... import``."""
    lines = ["import importlib, sys"]
    for old, home in MOVED.items():
        lines.append(f"m = importlib.import_module({old!r}); assert m is sys.modules[{home!r}], {old!r}")
    lines += [
        "from aahp.planners import AAHP",
        "from aahp.random_maps import _reachable",
        "import aahp.plotting, aahp.nav.planners",
        "assert AAHP is aahp.nav.planners.AAHP and aahp.plotting is aahp.viz.plotting",
        "assert callable(aahp.scenario) and callable(aahp.sweep)",
        "print('ok')",
    ]
    out = subprocess.run([sys.executable, "-c", "\n".join(lines)], capture_output=True, text=True, check=False)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


def test_objects_pickled_under_the_old_paths_load() -> None:
    from aahp.worlds.world import Circle

    # A pickle written before the floors names the old module; it loads the same class.
    new = pickle.dumps(Circle(1.0, 2.0, 0.5), protocol=2)
    assert b"aahp.worlds.world" in new
    data = new.replace(b"aahp.worlds.world", b"aahp.world")
    c = pickle.loads(data)
    assert type(c) is Circle and c == Circle(1.0, 2.0, 0.5)
