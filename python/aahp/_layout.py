"""The package's floors, and the flat module paths it had before them.

Each module lives on one floor and imports only from its own floor and the floors below
(``tests/test_layout.py`` reads every module's imports with :mod:`ast` and holds it to that):

=====  ================  ==========================================================================
floor  package           what lives there
=====  ================  ==========================================================================
0      ``aahp._aahp``    the compiled core (``crates/aahp-py`` binding ``crates/aahp-core``)
1      ``aahp.worlds``   what the robot is in and what it must do: shapes and worlds (``world``),
                         map files (``maps``), occupancy-grid A* (``grid``), movers on routes
                         (``dynamic``), people who react (``crowd``), the scenario (``scenario``)
2      ``aahp.nav``      the robot side: AHP (``ahp``), the planners (``planners``), perception and
                         re-planning wrappers (``tracking``, ``replan``), the ``navigator``, and its
                         one-scan view (``local``)
3      ``aahp.sim``      the one simulation loop, outcomes, metrics, ``compare``
4      ``aahp.studies``  many episodes: seeded random worlds (``random_maps``, ``dynamic_worlds``,
                         ``crowd_worlds``), ``sweep``, the paper's ``claims``, tables (``report``)
5      ``aahp.viz``      figures (``plotting``)
6      hosts             the command line (``aahp.cli``, ``aahp.__main__``), ROS 2 (``aahp.ros``)
=====  ================  ==========================================================================

``aahp`` itself (``aahp/__init__.py``) re-exports the public names of every floor, and this module
keeps the old flat paths (``aahp.world``, ``aahp.planners``, ``aahp.plotting``, ... :data:`MOVED`)
as aliases: ``import aahp.world`` gives the module ``aahp.worlds.world`` itself (one module object
under two names: the same functions, classes and state).

>>> import aahp, aahp.world, aahp.worlds.world
>>> aahp.world is aahp.worlds.world
True
>>> floor("aahp.nav.planners"), floor("aahp.sim"), floor("aahp")
(2, 3, None)
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import types
from typing import Any, Sequence

#: The floors, bottom to top: the packages or modules on each.
FLOORS: tuple[tuple[str, ...], ...] = (
    ("aahp._aahp",),
    ("aahp.worlds",),
    ("aahp.nav",),
    ("aahp.sim",),
    ("aahp.studies",),
    ("aahp.viz",),
    ("aahp.cli", "aahp.__main__", "aahp.ros"),
)

#: The flat paths of before the floors (users' imports) and the modules' homes.
MOVED: dict[str, str] = {
    "aahp.world": "aahp.worlds.world",
    "aahp.maps": "aahp.worlds.maps",
    "aahp.grid": "aahp.worlds.grid",
    "aahp.dynamic": "aahp.worlds.dynamic",
    "aahp.crowd": "aahp.worlds.crowd",
    "aahp.scenario": "aahp.worlds.scenario",
    "aahp.ahp": "aahp.nav.ahp",
    "aahp.planners": "aahp.nav.planners",
    "aahp.tracking": "aahp.nav.tracking",
    "aahp.replan": "aahp.nav.replan",
    "aahp.navigator": "aahp.nav.navigator",
    "aahp.local": "aahp.nav.local",
    "aahp.random_maps": "aahp.studies.random_maps",
    "aahp.dynamic_worlds": "aahp.studies.dynamic_worlds",
    "aahp.crowd_worlds": "aahp.studies.crowd_worlds",
    "aahp.sweep": "aahp.studies.sweep",
    "aahp.claims": "aahp.studies.claims",
    "aahp.report": "aahp.studies.report",
    "aahp.plotting": "aahp.viz.plotting",
}


def floor(module: str) -> int | None:
    """The floor of ``module`` (a dotted name), or None for the package's front (``aahp`` and
    this module) and the old paths."""
    for k, names in enumerate(FLOORS):
        if any(module == n or module.startswith(n + ".") for n in names):
            return k
    return None


class _Alias(importlib.abc.Loader):
    """Loads an old path as the module at its home (imported first if need be)."""

    def __init__(self, home: str) -> None:
        self.home = home
        self._spec: Any = None

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType:
        module = importlib.import_module(self.home)
        self._spec = module.__spec__
        return module

    def exec_module(self, module: types.ModuleType) -> None:
        # The import system gave the module the alias's spec: it keeps its own (reload, pickle).
        module.__spec__ = self._spec


class _Finder(importlib.abc.MetaPathFinder):
    """Finds the old paths of :data:`MOVED`."""

    def find_spec(self, fullname: str, path: Sequence[str] | None = None,
                  target: types.ModuleType | None = None) -> importlib.machinery.ModuleSpec | None:
        home = MOVED.get(fullname)
        if home is None:
            return None
        return importlib.machinery.ModuleSpec(fullname, _Alias(home))


def install(package: types.ModuleType) -> None:
    """Keep the old paths: the modules already imported are entered under their old names now
    (and, as before, as attributes of ``package`` where it binds no other object to the name:
    ``aahp.scenario`` stays the function); the others when first imported by an old name."""
    for old, home in MOVED.items():
        module = sys.modules.get(home)
        if module is None:
            continue
        sys.modules.setdefault(old, module)
        name = old.rpartition(".")[2]
        if not hasattr(package, name):
            setattr(package, name, module)
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.insert(0, _Finder())


__all__ = ["FLOORS", "MOVED", "floor", "install"]
