"""The Udacity arm of the original world (assets/arm.urdf): a turning base, two pitch joints,
the gripper's boxes. env.dof=2 locks the base at 0 (the original's LOCKBASE); 3 unlocks it."""

from __future__ import annotations

from importlib import resources

import numpy as np

from pixelreach.sim.robots.robot import ROBOTS, Reach, Robot

URDF = str(resources.files("pixelreach.sim") / "assets" / "arm.urdf")

# The probe at the gripper's centre: the original measured distance and ground contact with it.
MIDDLE_OFFSET = np.array([0.0, 0.0, 0.76])  # from the joint2 pivot, metres
MIDDLE_HALF = np.array([0.005, 0.005, 0.035])  # half sizes, metres
TIP_OFFSET = np.array([0.0, 0.0, 0.795])  # far end of gripper_middle, metres

ARM_LINKS = (
    "base",
    "joint1",
    "link1",
    "joint2",
    "link2",
    "gripperbase",
    "gripper_middle",
    "gripper_left",
    "gripper_right",
)
# Fingertips: 0.71 + 0.87 m from joint1.
SWEEP_RADIUS = {"base": 1.9, "joint1": 1.65, "joint2": 0.95}
REST_POSE = {"base": 0.0, "joint1": 0.0, "joint2": 0.25}  # radians (the original's resetPos)
BASE_LIMIT = 0.75  # the URDF's base joint range is ±0.75 rad
LINK1, LINK2 = 0.71, 0.795  # joint1 to joint2 and joint2 to the tip, metres
PIVOT_Z = 0.30  # joint1's pivot height, metres (x = 0)
JOINT_RANGE = (-0.75, 2.0)  # the URDF's joint1 and joint2 limits, radians


@ROBOTS.register("udacity")
class Udacity(Robot):
    urdf = URDF
    controlled = {2: ("joint1", "joint2"), 3: ("base", "joint1", "joint2")}
    joints = ("base", "joint1", "joint2")
    rest_pose = REST_POSE
    increment = 0.15  # the original's actionJointDelta
    base_joint, base_limit = "base", BASE_LIMIT
    max_torque, torque_limit, friction = 20.0, 1000.0, 0.0
    ground_link, links = "base", ARM_LINKS
    end_effector = "gripperbase"  # the original's COLLISION_POINT
    probe_link = "gripper_middle"
    probe_offset, probe_half, tip_offset = MIDDLE_OFFSET, MIDDLE_HALF, TIP_OFFSET
    sweep_radius = SWEEP_RADIUS
    reach = Reach(PIVOT_Z, LINK1, LINK2, JOINT_RANGE)
    # Some link can touch the tube with the probe above the ground from x = 0.65 m out to
    # x = 1.5 m (joints within JOINT_RANGE; tests/sim/test_reachable.py searches for the poses);
    # turned by the base, that is the radius of the annulus.
    tube_reach = (0.65, 1.5)
    ground_z_max = 1.7  # the probe's lowest point at rest is 1.735 m
    workspace = {
        "target_x": 1.15,
        "target_x_range": (0.9, 1.3),
        "target_radius_range": (0.9, 1.3),
        # the tip's reach with the elbow bent forward is [0.816, 1.505] m
        "goal_radius_range": (0.9, 1.45),
        "goal_angle_range": (0.3, 1.5),
    }
    # 3 m from the arm's plane, looking along +y at its middle
    side_camera = {
        "eye": [0.5, -3.0, 0.85],
        "target": [0.5, 0.0, 0.85],
        "up": [0.0, 0.0, 1.0],
        "fov": 60.0,
    }
    # 0.7 m above the gripper's centre, level, looking straight down, image up along the arm
    wrist_camera = {
        "eye": [0.0, 0.0, 0.7],
        "target": [0.0, 0.0, -1.0],
        "up": [1.0, 0.0, 0.0],
        "fov": 60.0,
    }
