"""Everything that calls pybullet: the client, the robots and their arm, the world, contacts."""

from pixelreach.sim.arm import Arm
from pixelreach.sim.client import BulletSim
from pixelreach.sim.control import (
    decode_action,
    joint_torques,
    position_targets,
    velocity_targets,
)
from pixelreach.sim.geometry import box_distance, oriented_box_aabb
from pixelreach.sim.robots import ROBOTS, Reach, Robot
from pixelreach.sim.world import Touch, TubeSpec, World

__all__ = [
    "Arm",
    "ROBOTS",
    "Reach",
    "Robot",
    "BulletSim",
    "decode_action",
    "joint_torques",
    "position_targets",
    "velocity_targets",
    "box_distance",
    "oriented_box_aabb",
    "Touch",
    "TubeSpec",
    "World",
]
