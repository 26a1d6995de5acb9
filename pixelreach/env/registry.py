"""The env's extension points, each a registry filled by its classes' decorators: control modes
(env/actuation.py), tasks (env/task.py, env/point_reach.py) and reward modes (env/rewards.py).
EnvConfig validates against these names; nothing else keeps a list of them."""

from __future__ import annotations

from pixelreach.registry import Registry

CONTROLS: Registry = Registry("env.control")  # name -> Actuator subclass
TASKS: Registry = Registry("env.task")  # name -> Task subclass
REWARDS: Registry = Registry("env.reward")  # name -> RewardMode subclass
