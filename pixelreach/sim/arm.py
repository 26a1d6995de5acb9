"""The two-link arm of the original world, loaded from its URDF asset."""

from __future__ import annotations

from importlib import resources

import numpy as np

from pixelreach.sim.client import BulletSim
from pixelreach.sim.geometry import oriented_box_aabb

URDF = str(resources.files("pixelreach.sim") / "assets" / "arm.urdf")

# The probe at the gripper's centre: the original measured distance and ground contact with it.
MIDDLE_OFFSET = np.array([0.0, 0.0, 0.76])  # from the joint2 pivot, metres
MIDDLE_HALF = np.array([0.005, 0.005, 0.035])  # half sizes, metres
TIP_OFFSET = np.array([0.0, 0.0, 0.795])  # far end of gripper_middle, metres

ARM_LINKS = ("base", "joint1", "link1", "joint2", "link2", "gripperbase",
             "gripper_middle", "gripper_left", "gripper_right")
# Farthest any arm point lies from each joint's axis, metres (fingertips: 0.71 + 0.87 m from
# joint1). Turning a joint by dq moves no point further than radius * dq.
SWEEP_RADIUS = {"base": 1.9, "joint1": 1.65, "joint2": 0.95}
REST_POSE = {"base": 0.0, "joint1": 0.0, "joint2": 0.25}  # radians (reference §1.4 resetPos)


class Arm:
    """Joint bookkeeping and link geometry; motion is kinematic (teleport and hold)."""

    def __init__(self, sim: BulletSim, dof: int = 2):
        if dof not in (2, 3):
            raise ValueError(f"dof must be 2 or 3, got {dof}")
        self.sim = sim
        self.body = sim.load_urdf(URDF)
        joints = {name: (idx, child, lo, hi) for idx, name, child, lo, hi in sim.joints(self.body)}
        self.link_names = {-1: "world"} | {idx: child for idx, child, _, _ in joints.values()}
        self.link_index = {name: idx for idx, name in self.link_names.items()}
        # dof=2 locks the base at 0 (the original's LOCKBASE): only joint1 and joint2 move.
        self.joint_names = ("base", "joint1", "joint2") if dof == 3 else ("joint1", "joint2")
        self.joints = [joints[n][0] for n in self.joint_names]
        self.lower = np.array([joints[n][2] for n in self.joint_names])
        self.upper = np.array([joints[n][3] for n in self.joint_names])
        self.sweep_radius = np.array([SWEEP_RADIUS[n] for n in self.joint_names])
        self._all_joints = [joints[n][0] for n in ("base", "joint1", "joint2")]
        self._middle = self.link_index["gripper_middle"]
        self.angles = np.zeros(len(self.joints))
        self.reset()

    @property
    def rest_angles(self) -> np.ndarray:
        return np.array([REST_POSE[n] for n in self.joint_names])

    def reset(self, angles=None) -> None:
        for j in self._all_joints:
            self.sim.teleport_joint(self.body, j, 0.0)
        self.set_angles(self.rest_angles if angles is None else angles)

    def set_angles(self, angles) -> None:
        self.angles = np.array(angles, dtype=np.float64)
        for j, a in zip(self.joints, self.angles):
            self.sim.teleport_joint(self.body, j, a)

    def read_angles(self) -> tuple[np.ndarray, np.ndarray]:
        """Angles and velocities as the physics has them (torque mode)."""
        return self.sim.joint_states(self.body, self.joints)

    def middle_frame(self) -> tuple[np.ndarray, np.ndarray]:
        return self.sim.link_pose(self.body, self._middle)

    def middle_aabb(self, frame=None) -> np.ndarray:
        pos, rot = frame if frame is not None else self.middle_frame()
        return oriented_box_aabb(pos, rot, MIDDLE_OFFSET, MIDDLE_HALF)

    def tip(self, frame=None) -> np.ndarray:
        pos, rot = frame if frame is not None else self.middle_frame()
        return pos + rot @ TIP_OFFSET
