"""The ``>>>`` examples in the docstrings of every module of the package run and give what they show.

The modules are enumerated with :mod:`pkgutil`, so a new module is covered without editing this
file. Each example must be self-contained (doctest runs it in the module's namespace, but an
example is documentation: it imports what it uses).
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import aahp

#: Modules that are not imported: importing ``aahp.__main__`` runs the command line and exits
#: (its code is one call to ``aahp.cli.main``, whose commands ``tests/test_cli.py`` runs).
NOT_IMPORTED = {"aahp.__main__"}

#: Modules without examples, and why. Every other module must have at least one.
NO_EXAMPLES = {
    "aahp._aahp": "the compiled binding; its Python-facing wrappers carry the examples",
    "aahp.cli": "the command line; tests/test_cli.py runs its commands",
    "aahp.viz.plotting": "figures; tests/test_plotting.py draws them",
    "aahp.worlds": "a floor's table of contents; its modules carry the examples",
    "aahp.nav": "a floor's table of contents; its modules carry the examples",
    "aahp.studies": "a floor's table of contents; its modules carry the examples",
    "aahp.viz": "a floor's table of contents; its modules carry the examples",
    "aahp.ros.planner_node": "a ROS 2 node; tests/test_ros.py runs it over DDS",
    "aahp.ros.sim_node": "a ROS 2 node; tests/test_ros.py runs it over DDS",
}
#: Modules that need the extra aahp[ros] (rclpy).
NEEDS_ROS = {"aahp.ros.planner_node", "aahp.ros.sim_node"}


def package_modules() -> list[str]:
    names = ["aahp"] + [m.name for m in pkgutil.walk_packages(aahp.__path__, prefix="aahp.")]
    return sorted(n for n in names if n not in NOT_IMPORTED)


MODULES = package_modules()


def test_every_module_is_enumerated() -> None:
    # A broken enumeration would silently test nothing.
    expected = {"aahp", "aahp.nav.ahp", "aahp.worlds.grid", "aahp.worlds.maps", "aahp.nav.planners",
                "aahp.worlds.scenario", "aahp.sim", "aahp.worlds.world", "aahp._aahp", "aahp._layout"}
    assert expected <= set(MODULES), sorted(expected - set(MODULES))
    assert set(NO_EXAMPLES) <= set(MODULES), "NO_EXAMPLES names a module that no longer exists"


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    if name in NEEDS_ROS:
        pytest.importorskip("rclpy")
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    failures: list[str] = []
    for test in finder.find(module, name):
        runner.run(test, out=failures.append)
    result = runner.summarize(verbose=False)
    if name in NO_EXAMPLES:
        assert result.attempted == 0, f"{name} has examples now: remove it from NO_EXAMPLES"
    else:
        assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed:\n" + "".join(failures)
