"""The Udacity arm with a wrist (assets/arm4.urdf): a pitch joint about +y between link2 and the
gripper base, at link2's far end, 0.66 m above joint2 (z = 1.67 at rest), and the base unlocked:
base, joint1, joint2, wrist, 4 DoF. At wrist = 0 it is the Udacity arm, box for box."""

from __future__ import annotations

from importlib import resources

import numpy as np

from pixelreach.sim.robots.robot import ROBOTS
from pixelreach.sim.robots.udacity import Udacity

WRIST = 0.66  # m: the wrist pivot above joint2's


@ROBOTS.register("udacity4")
class Udacity4(Udacity):
    urdf = str(resources.files("pixelreach.sim") / "assets" / "arm4.urdf")
    controlled = {4: ("base", "joint1", "joint2", "wrist")}
    joints = ("base", "joint1", "joint2", "wrist")
    rest_pose = {**Udacity.rest_pose, "wrist": 0.0}
    # the gripper's links now hang from the wrist pivot
    probe_offset = Udacity.probe_offset - np.array([0.0, 0.0, WRIST])
    tip_offset = Udacity.tip_offset - np.array([0.0, 0.0, WRIST])
    # The fingertips lie 0.21 m from the wrist's axis; bent, the gripper stays within
    # 0.66 + 0.21 m of joint2, inside the Udacity arm's radii of the other joints.
    sweep_radius = {**Udacity.sweep_radius, "wrist": 0.25}
