"""aahp: the Adaptive AHP (AAHP) local path planner for mobile robots.

A Rust core (lidar ray casting, A*, batch AHP scoring, per-step decisions) with a Python front
(scenarios, the simulation loop, metrics, tables, plots, command line). Units are metres and radians.

>>> import aahp
>>> aahp.ahp.full_weight_set().shape
(637, 3)
"""

from aahp import ahp
from aahp import grid
from aahp import maps, world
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
from aahp.world import Circle, Polygon, Rect, World
from aahp.dynamic import Mover
from aahp.local import LocalPlanner
from aahp.navigator import Command, LaserScan, Navigator
from aahp.sweep import SweepError, read_sweep, sweep
from aahp.random_maps import random_scenario, random_scenarios
from aahp import dynamic_worlds  # registers the changing-world kinds of random_scenarios
from aahp import crowd_worlds  # registers the crowd kinds (circle_crossing, square_crossing, crowd_rooms)
from aahp.planners import AAHP, AHP, APF, DWA, ORCA, Costs, Planner, PurePursuit
from aahp.scenario import Scenario, load_scenario, scenario
from aahp.sim import OUTCOMES, PAPER_METHODS, Decision, Result, compare, simulate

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
