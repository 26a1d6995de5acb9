"""The KUKA LBR iiwa, 7 DoF: pybullet_data's kuka_iiwa/model.urdf with its kinematics and
inertials as they are, colliding as cylinders and drawn as octagonal prisms, with a gripper
stand-in on the flange (the asset and how it is made: iiwa_urdf.py)."""

from __future__ import annotations

from pixelreach.sim.robots.iiwa_urdf import (
    JOINTS,
    LINKS,
    MIDDLE_HALF,
    MIDDLE_OFFSET,
    TIP_OFFSET,
    URDF,
)
from pixelreach.sim.robots.robot import ROBOTS, Reach, Robot


@ROBOTS.register("iiwa")
class Iiwa(Robot):
    urdf = str(URDF)
    controlled = {7: JOINTS}
    joints = JOINTS
    # Upright, the forearm leaning 0.25 rad toward the tube, as the Udacity arm's rest pose
    rest_pose = {**dict.fromkeys(JOINTS, 0.0), JOINTS[3]: -0.25}
    increment = 0.15  # rad, the Udacity arm's
    base_joint, base_limit = JOINTS[0], 2.96705972839
    # N·m a joint: at 40, the real arm's smallest rating, the real links' inertias let random
    # torques throw it to the ground within a second (docs/preset-choices.md has the runs).
    # The model's <limit effort> is 300.
    max_torque, torque_limit, friction = 10.0, 300.0, 0.0
    ground_link = LINKS[0]
    links = (*LINKS, "gripperbase", "gripper_middle")
    end_effector = "gripperbase"
    probe_link = "gripper_middle"
    probe_offset, probe_half, tip_offset = MIDDLE_OFFSET, MIDDLE_HALF, TIP_OFFSET
    # Farthest arm point from each joint's axis over the joints' ranges (m), with a margin:
    # the chain beyond joint 2 is 0.42 + 0.40 + 0.081 m to joint 7's frame, then the stand-in's
    # 0.155 m.
    sweep_radius = dict(zip(JOINTS, (1.25, 1.2, 0.8, 0.8, 0.4, 0.4, 0.15), strict=True))
    # In the plane: joint 2's pivot at 0.36 m, 0.42 m to joint 4, and joint 4 to the tip with
    # joint 6 straight (0.40 + 0.081 + 0.155 m): the same straight-wrist reach as udacity4's.
    reach = Reach(0.36, 0.42, 0.636, (-2.09439510239, 2.09439510239))
    tube_reach = (0.35, 0.95)  # m: touched by the gripper alone (tests/sim/test_reachable.py)
    ground_z_max = 1.2  # m: the probe's lowest point at rest is 1.326 m
    workspace = {
        "target_x": 0.65,
        "target_x_range": (0.5, 0.8),
        "target_radius_range": (0.5, 0.8),
        # the tip's reach with joint 6 straight is [0.56, 1.056] m
        "goal_radius_range": (0.65, 1.0),
        "goal_angle_range": (0.3, 1.5),
    }
    # 1.7 m from the arm's plane, level, looking along +y at the middle of its reach
    side_camera = {
        "eye": [0.35, -1.7, 0.7],
        "target": [0.35, 0.0, 0.7],
        "up": [0.0, 0.0, 1.0],
        "fov": 60.0,
    }
    # 0.5 m above the gripper's centre (the Udacity arm's 0.7, scaled to the shorter arm),
    # looking straight down, image up along the arm
    wrist_camera = {
        "eye": [0.0, 0.0, 0.5],
        "target": [0.0, 0.0, -1.0],
        "up": [1.0, 0.0, 0.0],
        "fov": 60.0,
    }
