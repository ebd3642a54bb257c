"""aahp: the Adaptive AHP (AAHP) local path planner for mobile robots.

A Rust core (lidar ray casting, A*, batch AHP scoring, per-step decisions) with a Python front
(scenarios, the simulation loop, metrics, tables, plots, command line). Units are metres and radians.

>>> import aahp
>>> aahp.ahp.full_weight_set().shape
(637, 3)

The package is built in floors, each importing only the ones below it (:mod:`aahp._layout`):
``aahp.worlds`` (worlds, maps, movers, the scenario), ``aahp.nav`` (AHP, the planners, the
navigator), ``aahp.sim`` (the loop), ``aahp.studies`` (random worlds, sweeps, claims, tables),
``aahp.viz`` (figures), and the hosts ``aahp.cli`` and ``aahp.ros``.
"""

import sys as _sys

from aahp.nav import ahp
from aahp.worlds import grid
from aahp.worlds import maps, world
from aahp._aahp import (
    AahpError,
    EndpointError,
    GeometryError,
    GridError,
    InvalidMatrixError,
    InvalidValueError,
    MapFormatError,
    ScenarioError,
    ShapeError,
    TooLargeError,
    UnknownMethodError,
    UnreachableError,
)
from aahp.worlds.world import Circle, Polygon, Rect, World
from aahp.worlds.dynamic import Mover
from aahp.nav.local import LocalPlanner
from aahp.nav.navigator import Command, LaserScan, Navigator
from aahp.studies.sweep import SweepError, read_sweep, sweep
from aahp.studies.random_maps import random_scenario, random_scenarios
from aahp.studies import dynamic_worlds  # registers the changing-world kinds of random_scenarios
from aahp.studies import crowd_worlds  # registers the crowd kinds (circle_crossing, square_crossing, crowd_rooms)
from aahp.nav.planners import AAHP, AHP, APF, DWA, ORCA, Costs, Planner, PurePursuit
from aahp.worlds.scenario import Scenario, load_scenario, scenario
from aahp.sim import OUTCOMES, PAPER_METHODS, Decision, Result, compare, simulate
from aahp import _layout

_layout.install(_sys.modules[__name__])  # the flat paths of before the floors: aahp.world, aahp.planners, ...

__version__ = "0.1.0"

__all__ = [
    "AAHP",
    "AHP",
    "APF",
    "Costs",
    "DWA",
    "Command",
    "Decision",
    "LaserScan",
    "ORCA",
    "crowd_worlds",
    "LocalPlanner",
    "Navigator",
    "Mover",
    "SweepError",
    "dynamic_worlds",
    "random_scenario",
    "random_scenarios",
    "read_sweep",
    "sweep",
    "OUTCOMES",
    "PAPER_METHODS",
    "Planner",
    "PurePursuit",
    "Result",
    "Scenario",
    "compare",
    "load_scenario",
    "scenario",
    "simulate",
    "AahpError",
    "Circle",
    "EndpointError",
    "GeometryError",
    "GridError",
    "InvalidMatrixError",
    "InvalidValueError",
    "MapFormatError",
    "Polygon",
    "Rect",
    "ScenarioError",
    "ShapeError",
    "TooLargeError",
    "UnknownMethodError",
    "UnreachableError",
    "World",
    "ahp",
    "grid",
    "maps",
    "world",
]
