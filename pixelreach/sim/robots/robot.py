"""What a robot declares: the arm's body, how its joints are driven, what counts as a touch, and
where the camera looks. A robot is a ``Robot`` subclass of class attributes, registered in
``ROBOTS``; ``Arm`` (sim/arm.py), the world and the env read nothing else about it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pixelreach.registry import Registry


@dataclass(frozen=True)
class Reach:
    """The planar two-link geometry the env's reach checks and goal placements use (metres,
    rad): the shoulder's pivot height above the base, the shoulder to the elbow, the elbow to the
    tip, and the range both joints share."""

    pivot_z: float
    link1: float
    link2: float
    joint_range: tuple[float, float]


class Robot:
    """Every field is a class attribute; a subclass sets them all (see udacity.py)."""

    name: ClassVar[str]  # set by @ROBOTS.register
    urdf: ClassVar[str]  # a path: a package asset, or pybullet_data's
    # env.dof -> the controlled joints, in action order (action a moves joint a // 2)
    controlled: ClassVar[dict[int, tuple[str, ...]]]
    joints: ClassVar[tuple[str, ...]]  # every joint that moves at all: reset puts them at 0
    rest_pose: ClassVar[dict[str, float]]  # rad, the controlled joints' reset angles
    increment: ClassVar[float]  # rad: a discrete move's step (env.joint_delta's default)
    base_joint: ClassVar[str]  # the joint env.base_limit bounds (about the vertical)
    base_limit: ClassVar[float]  # rad: the URDF's ±range of base_joint
    max_torque: ClassVar[float]  # N·m per joint: env.max_torque's default under torque control
    torque_limit: ClassVar[float]  # N·m: the most env.max_torque may be
    friction: ClassVar[float]  # N·m: Coulomb friction of the unpowered joints (their damping)
    ground_link: ClassVar[str]  # stands on the ground: torque mode drops their fixed contact
    links: ClassVar[tuple[str, ...]]  # links that count for objective=arm
    end_effector: ClassVar[str]  # the one link that counts for objective=gripper
    # The probe: a box on probe_link (offset and half sizes in its frame) that distances and
    # ground contact are measured with, and the tip, the point-task's end, in the same frame.
    probe_link: ClassVar[str]
    probe_offset: ClassVar[np.ndarray]
    probe_half: ClassVar[np.ndarray]
    tip_offset: ClassVar[np.ndarray]
    # Farthest any arm point lies from each joint's axis (metres): turning a joint by dq moves
    # no point further than radius * dq, which lets a move skip its in-between contact checks.
    sweep_radius: ClassVar[dict[str, float]]
    reach: ClassVar[Reach]
    tube_reach: ClassVar[tuple[float, float]]  # m: where a tube can stand and be touched
    ground_z_max: ClassVar[float]  # m: env.ground_z's bound, below the probe at rest
    # The env's placement keys a config leaves null (env/config.py): target_x, target_x_range,
    # target_radius_range, goal_radius_range, goal_angle_range, all within the reach above
    workspace: ClassVar[dict]
    # The camera framing the workspace: CameraSpec fields a config leaves at their defaults take
    # these, the side view for a world mount and the wrist view (offsets) for a gripper mount.
    side_camera: ClassVar[dict]
    wrist_camera: ClassVar[dict]


ROBOTS: Registry[type[Robot]] = Registry("env.robot")
