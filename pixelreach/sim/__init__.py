"""Everything that calls pybullet: the client, the arm, the world, contacts."""

from pixelreach.sim.arm import (
    ARM_LINKS,
    BASE_LIMIT,
    JOINT_RANGE,
    LINK1,
    LINK2,
    PIVOT_Z,
    Arm,
)
from pixelreach.sim.client import BulletSim
from pixelreach.sim.control import (
    decode_action,
    joint_torques,
    position_targets,
    velocity_targets,
)
from pixelreach.sim.geometry import box_distance, oriented_box_aabb
from pixelreach.sim.world import Touch, TubeSpec, World

__all__ = [
    "ARM_LINKS",
    "BASE_LIMIT",
    "JOINT_RANGE",
    "LINK1",
    "LINK2",
    "PIVOT_Z",
    "Arm",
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
