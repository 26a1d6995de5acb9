"""The env's extension points, each a registry filled by its classes' decorators: control modes
(env/actuation.py), tasks (env/task.py, env/point_reach.py), reward modes (env/rewards.py) and
robots (sim/robots/, kept in sim: the world builds them). EnvConfig validates against these
names; nothing else keeps a list of them."""

from __future__ import annotations

from pixelreach.registry import Registry
from pixelreach.sim.robots import ROBOTS

CONTROLS: Registry = Registry("env.control")  # name -> Actuator subclass
TASKS: Registry = Registry("env.task")  # name -> Task subclass
REWARDS: Registry = Registry("env.reward")  # name -> RewardMode subclass

__all__ = ["CONTROLS", "REWARDS", "ROBOTS", "TASKS"]
