"""The pybullet layer: URDF numbers, per-client isolation, contacts, the contact-checked sweep."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from pixelreach.sim import BulletSim, TubeSpec, World
from pixelreach.sim.robots.udacity import ARM_LINKS


@pytest.fixture
def world():
    sim = BulletSim()
    yield World(sim, dof=2, tube=TubeSpec())
    sim.close()


def test_urdf_joint_limits_and_links(world):
    arm = world.arm
    assert arm.joint_names == ("joint1", "joint2")
    np.testing.assert_allclose(arm.lower, [-0.75, -0.75])
    np.testing.assert_allclose(arm.upper, [2.0, 2.0])
    assert set(ARM_LINKS) <= set(arm.link_index)
    np.testing.assert_allclose(arm.angles, [0.0, 0.25])  # the reset pose


def test_tip_at_rest_by_hand(world):
    # joint2 pivot (0, 0, 1.01); tip 0.795 m along the arm at 0.25 rad from vertical:
    # (0.795 sin .25, 0, 1.01 + 0.795 cos .25) = (0.196686, 0, 1.780285)
    np.testing.assert_allclose(world.arm.tip(), [0.196686, 0.0, 1.780285], atol=2e-6)


def test_tip_with_arm_horizontal(world):
    world.arm.set_angles([math.pi / 2, 0.0])  # link1 along +x from joint1 at z = 0.30
    # joint2 at (0.71, 0, 0.30), tip 0.795 further along x
    np.testing.assert_allclose(world.arm.tip(), [1.505, 0.0, 0.30], atol=1e-6)


def test_tube_spec_and_placement(world):
    np.testing.assert_allclose(world.sim.body_position(world.tube), [1.15, 0.0, 0.075])
    np.testing.assert_allclose(world.tube_aabb(), [[1.10, -0.05, 0.0], [1.20, 0.05, 0.15]])
    world.place_tube(0.95)
    np.testing.assert_allclose(world.sim.body_position(world.tube), [0.95, 0.0, 0.075])
    np.testing.assert_allclose(world.tube_aabb(), [[0.90, -0.05, 0.0], [1.00, 0.05, 0.15]])


@pytest.mark.parametrize(
    ("angles", "links", "grounded"),
    [
        ((0.0, 0.25), set(), False),  # rest: far from everything
        ((1.0, 1.4), {"gripper_middle"}, False),
        ((1.1, 1.15), {"gripperbase"}, False),
        ((1.45, 0.5), {"link2"}, False),
        ((0.8, 2.0), set(), True),  # gripper_middle below z = 0.05, tube untouched
    ],
)
def test_touch_reports_links_and_ground(world, angles, links, grounded):
    world.arm.set_angles(angles)
    touch = world.touch()
    assert touch.links == links
    assert touch.grounded is grounded
    assert touch.any is (bool(links) or grounded)
    assert grounded is bool(world.arm.middle_aabb()[0, 2] <= world.ground_z)


def test_move_without_contact_reaches_its_target(world):
    touch = world.move([0.15, 0.25], 4, frozenset(ARM_LINKS))
    assert not touch.any
    np.testing.assert_allclose(world.arm.angles, [0.15, 0.25])


def test_move_stops_at_the_first_contact_substep(world):
    # (1.5, 0.25) -> (1.65, 0.25) in 4 substeps of 0.0375 rad: link2 hits the tube on the 2nd
    world.arm.set_angles([1.5, 0.25])
    touch = world.move([1.65, 0.25], 4, frozenset(ARM_LINKS))
    assert touch.links == {"link2"}
    np.testing.assert_allclose(world.arm.angles, [1.575, 0.25])


def test_links_outside_stop_links_do_not_stop_the_sweep(world):
    # (1.3, 0.55) -> (1.5, 0.55) in 0.05 rad substeps: link2 meets the tube at 1.45
    world.arm.set_angles([1.3, 0.55])
    touch = world.move([1.5, 0.55], 4, frozenset(ARM_LINKS))
    assert touch.links == {"link2"}
    np.testing.assert_allclose(world.arm.angles, [1.45, 0.55])
    # when link2 may touch (only "base" stops the sweep), the arm goes on to its target
    world.arm.set_angles([1.3, 0.55])
    touch = world.move([1.5, 0.55], 4, frozenset({"base"}))
    assert "link2" in touch.links
    np.testing.assert_allclose(world.arm.angles, [1.5, 0.55])


def test_one_big_step_cannot_jump_through_the_tube(world):
    # without substeps the arm would pass through: at (1.65, 0.25) and beyond it still overlaps,
    # but the sweep must report the first pose of contact, not the last
    world.arm.set_angles([1.2, 0.25])
    touch = world.move([2.0, 0.25], 16, frozenset(ARM_LINKS))
    assert touch.links
    assert world.arm.angles[0] < 1.65


def test_two_clients_are_independent():
    a, b = BulletSim(), BulletSim()
    try:
        wa, wb = World(a), World(b)
        assert a._id != b._id
        wa.arm.set_angles([1.0, 1.0])
        wa.place_tube(0.9)
        np.testing.assert_allclose(wb.arm.read_angles()[0], [0.0, 0.25])
        np.testing.assert_allclose(b.body_position(wb.tube), [1.15, 0.0, 0.075])
    finally:
        a.close()
        b.close()


def test_sim_close_twice_is_safe():
    sim = BulletSim()
    assert sim.connected
    sim.close()
    sim.close()
    assert not sim.connected


def test_unknown_renderer_is_rejected():
    with pytest.raises(ValueError, match="renderer"):
        BulletSim(renderer="vulkan")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 display check is Linux's")
def test_gui_without_display_raises_instead_of_exiting():
    # pybullet's GUI calls exit(1) without an X server, so probe it in a child process
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    code = (
        "from pixelreach.env import PixelReachEnv\n"
        "try:\n    PixelReachEnv(render_mode='human')\n"
        "except RuntimeError as e:\n    print('raised:', e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 0, out.stderr
    assert "raised:" in out.stdout and "DISPLAY" in out.stdout


def test_the_kept_pose_follows_every_way_the_joints_move(world):
    """gripper_middle's pose is read once per pose and kept: whatever moves the joints (a
    teleport, a state restore, physics steps, a hard end stop) must show in the next read."""
    arm, sim = world.arm, world.sim

    def fresh():  # straight from pybullet, bypassing the kept pose
        pos, rot = sim.link_pose(arm.body, arm.link_index["gripper_middle"])
        return pos + rot @ np.array([0.0, 0.0, 0.795])

    moves = [
        lambda: arm.set_angles([0.6, 0.4]),
        lambda: arm.set_state([0.2, 1.0], [0.0, 0.0]),
        lambda: world.drive([5.0, -5.0], 12, frozenset(), stop_on_ground=False),
        lambda: arm.reset(),
    ]
    world.torque_mode()
    for move in moves:
        before = arm.tip()
        move()
        np.testing.assert_allclose(arm.tip(), fresh(), atol=1e-12)
        assert not np.allclose(arm.tip(), before)  # it did move
