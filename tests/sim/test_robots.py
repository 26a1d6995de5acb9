"""Every registered robot's declarations agree with its URDF and with each other: the joints and
links it names exist, its rest pose lies within its limits, its straight arm's tip is where its
planar reach puts it, its sweep radii bound how far a move carries the tip, and its side camera
sees the arm."""

from __future__ import annotations

import numpy as np
import pytest

from pixelreach.camera import CameraSpec, TopCameraSpec, project
from pixelreach.env.observation import framed
from pixelreach.sim import ROBOTS, Arm, BulletSim

ROBOT_DOFS = [(name, dof) for name, robot in ROBOTS.items() for dof in robot.controlled]


@pytest.fixture
def sim():
    s = BulletSim()
    yield s
    s.close()


@pytest.mark.parametrize(("name", "dof"), ROBOT_DOFS)
def test_declarations_match_the_urdf(sim, name, dof):
    robot = ROBOTS[name]
    arm = Arm(sim, dof, robot=name)
    assert arm.robot is robot and len(arm.joints) == dof
    assert set(robot.controlled[dof]) <= set(robot.joints)
    named = {robot.ground_link, robot.end_effector, robot.probe_link, *robot.links}
    assert named <= set(arm.link_index)
    assert robot.end_effector in robot.links and robot.probe_link in robot.links
    assert set(robot.rest_pose) >= set(robot.controlled[dof])
    assert np.all(arm.lower <= arm.angles) and np.all(arm.angles <= arm.upper)
    assert set(robot.sweep_radius) >= set(robot.joints)
    assert 0 < robot.increment <= robot.reach.joint_range[1] - robot.reach.joint_range[0]
    assert 0 < robot.max_torque <= robot.torque_limit and robot.friction >= 0
    assert robot.tube_reach[0] < robot.tube_reach[1]
    assert robot.ground_z_max < arm.middle_aabb()[0, 2]  # at rest the probe is above it


@pytest.mark.parametrize("name", ROBOTS.names())
def test_the_straight_arm_tip_is_where_its_reach_says(sim, name):
    robot = ROBOTS[name]
    dof = max(robot.controlled)
    arm = Arm(sim, dof, robot=name)
    arm.set_angles(np.zeros(dof))
    reach = robot.reach
    tip = [0.0, 0.0, reach.pivot_z + reach.link1 + reach.link2]
    assert arm.tip() == pytest.approx(tip, abs=1e-6)  # pybullet's float32 link frames


@pytest.mark.parametrize("name", ROBOTS.names())
def test_sweep_radii_bound_the_tips_travel(sim, name):
    robot = ROBOTS[name]
    dof = max(robot.controlled)
    arm = Arm(sim, dof, robot=name)
    rng = np.random.default_rng(0)
    for _ in range(20):
        start = rng.uniform(arm.lower, arm.upper)
        step = rng.uniform(-0.3, 0.3, dof)
        arm.set_angles(start)
        before = arm.tip()
        arm.set_angles(np.clip(start + step, arm.lower, arm.upper))
        moved = np.linalg.norm(arm.tip() - before)
        assert moved <= np.abs(arm.angles - start) @ arm.sweep_radius + 1e-9


@pytest.mark.parametrize("name", ROBOTS.names())
def test_the_side_camera_frames_the_arm(sim, name):
    robot = ROBOTS[name]
    arm = Arm(sim, max(robot.controlled), robot=name)
    spec = framed(CameraSpec(), robot)
    col, row = project(spec, arm.tip())[0]
    assert 0 <= col < spec.width and 0 <= row < spec.height


def test_the_udacity_framing_is_the_camera_defaults_and_the_wrist_preset():
    """The default arm's framing changes nothing a config already had (bit for bit)."""
    udacity = ROBOTS["udacity"]
    spec = CameraSpec()
    assert framed(spec, udacity) is spec
    wrist = framed(TopCameraSpec(mount="gripper"), udacity)
    assert (wrist.eye, wrist.target, wrist.up, wrist.fov) == (
        [0, 0, 0.7],
        [0, 0, -1],
        [1, 0, 0],
        60,
    )
    chosen = CameraSpec(eye=[1.0, -3.0, 1.0])  # a field set by the config stays
    assert framed(chosen, udacity).eye == [1.0, -3.0, 1.0]


def test_a_bad_name_is_refused_naming_the_key_and_the_choices():
    with pytest.raises(KeyError, match="env.robot='nope' must be one of iiwa, udacity, udacity4"):
        ROBOTS["nope"]
    from pixelreach.env import PixelReachEnv

    with pytest.raises(ValueError, match=r"^robot='nope' must be one of "):
        PixelReachEnv(robot="nope")


def test_udacity4_at_wrist_zero_is_the_udacity_arm_box_for_box(sim):
    """The wrist only adds a joint: straight, every link's box is where the 3-DoF arm has it
    (to pybullet's float32 link frames)."""
    from pixelreach.sim.client import pybullet

    three, four = Arm(sim, 3, robot="udacity"), Arm(BulletSim(), 4, robot="udacity4")
    for angles in ([0.0, 0.0, 0.25], [0.5, 1.1, -0.4], [-0.7, -0.6, 1.9]):
        three.set_angles(angles)
        four.set_angles([*angles, 0.0])
        for link in ROBOTS["udacity"].links:
            boxes = [
                np.array(arm.sim.call(pybullet.getAABB, arm.body, arm.link_index[link]))
                for arm in (three, four)
            ]
            assert boxes[1] == pytest.approx(boxes[0], abs=1e-6), (angles, link)
        assert four.tip() == pytest.approx(three.tip(), abs=1e-6)
        assert four.middle_aabb() == pytest.approx(three.middle_aabb(), abs=1e-6)
    four.sim.close()


def test_udacity4_wrist_pitches_the_gripper_about_its_pivot():
    sim = BulletSim()
    arm = Arm(sim, 4, robot="udacity4")
    arm.set_angles([0.0, 0.0, 0.0, np.pi / 2])  # arm straight up, gripper pitched to +x
    assert arm.tip() == pytest.approx([0.135, 0.0, 0.3 + 0.71 + 0.66], abs=1e-6)
    assert arm.link_names[arm.joints[3]] == "gripperbase"
    sim.close()
