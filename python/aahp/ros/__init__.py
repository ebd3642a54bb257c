"""aahp on ROS 2 (``pip install "aahp[ros]"``): the ``aahp_planner`` node, a second host of
:class:`aahp.Navigator`, and the ``aahp_sim`` node, the simulated world of a scenario.

``aahp ros planner [--params FILE]`` and ``aahp ros sim --scenario NAME|FILE`` run them
(``docs/ros.md``). Importing this package does not import ``rclpy``: the nodes live in
:mod:`aahp.ros.planner_node` and :mod:`aahp.ros.sim_node`, imported when run.

>>> import aahp.ros
>>> sc = ros_scenario(aahp.scenario("four_obstacles"))
>>> sc.kinematics, sc.sensing
('unicycle', 'scan')
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from aahp import _aahp
from aahp.ros.params import PARAMS, Param, defaults, params_yaml, planner_params, robot_scenario
from aahp.worlds.scenario import SCENARIO_NAMES, Scenario, load_scenario, scenario

#: The topics (SPEC sec. 10: a contract).
TOPICS = {"scan": "/scan", "odom": "/odom", "goal": "/goal_pose", "map": "/map", "plan": "/plan",
          "cmd_vel": "/cmd_vel", "local_plan": "/local_plan", "clock": "/clock",
          "status": "/aahp/status", "contacts": "/aahp/contacts"}


def ros_scenario(sc: Scenario) -> Scenario:
    """``sc`` as the ROS nodes run it: unicycle kinematics, decisions from the robot's scan
    (what ``aahp_sim`` publishes and ``aahp_planner`` decides from)."""
    return dataclasses.replace(sc, kinematics="unicycle", sensing="scan")


def find_scenario(name: str) -> Scenario:
    """A shipped scenario (``factory_workers``), a random one by name (``rosmap_walkers-0003``)
    or a TOML file, as :func:`ros_scenario`.

    Raises
    ------
    ScenarioError
        For a name that is none of these.
    """
    from aahp.studies.random_maps import parse_name, random_scenario

    if name in SCENARIO_NAMES:
        return ros_scenario(scenario(name))
    kind, seed = parse_name(name)
    if seed is not None:
        return ros_scenario(random_scenario(kind, seed))
    if Path(name).suffix.lower() == ".toml" or Path(name).exists():
        return ros_scenario(load_scenario(name))
    raise _aahp.ScenarioError(f"--scenario {name!r}: not a shipped scenario ({', '.join(SCENARIO_NAMES)}), "
                              "a random scenario's name (KIND-SEED, e.g. rosmap_walkers-0003) or a TOML file")


__all__ = ["PARAMS", "TOPICS", "Param", "defaults", "find_scenario", "params_yaml", "planner_params", "robot_scenario",
           "ros_scenario"]
