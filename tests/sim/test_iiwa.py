"""The iiwa's asset is pybullet_data's model with other shapes: the committed URDF is what its
generator writes, and every joint and link frame moves as the model's do."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet_data
import pytest

from pixelreach.sim import ROBOTS, Arm, BulletSim
from pixelreach.sim.client import pybullet
from pixelreach.sim.robots import iiwa_urdf

MODEL = str(Path(pybullet_data.getDataPath()) / iiwa_urdf.SOURCE)


def test_the_committed_asset_is_what_the_generator_writes():
    assert Path(str(iiwa_urdf.URDF)).read_text() == iiwa_urdf.build(MODEL)


def test_joints_and_link_frames_are_the_models():
    sim = BulletSim()
    arm = Arm(sim, 7, robot="iiwa")
    model = sim.call(pybullet.loadURDF, MODEL, basePosition=(3.0, 0.0, 0.0), useFixedBase=True)
    ours = {name: (idx, child, lo, hi) for idx, name, child, lo, hi in sim.joints(arm.body)}
    theirs = {name: (idx, child, lo, hi) for idx, name, child, lo, hi in sim.joints(model)}
    for name in iiwa_urdf.JOINTS:
        assert ours[name][1:] == theirs[name][1:]
        axes = [
            sim.call(pybullet.getJointInfo, b, t[name][0])[13]
            for b, t in ((arm.body, ours), (model, theirs))
        ]
        assert axes[0] == axes[1]
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = rng.uniform(arm.lower, arm.upper)
        arm.set_angles(q)
        for name, a in zip(iiwa_urdf.JOINTS, q, strict=True):
            sim.teleport_joint(model, theirs[name][0], a)
        for name in iiwa_urdf.JOINTS:
            mine = sim.call(pybullet.getLinkState, arm.body, ours[name][0])
            model_state = sim.call(pybullet.getLinkState, model, theirs[name][0])
            assert np.subtract(model_state[4], mine[4]) == pytest.approx([3.0, 0.0, 0.0], abs=1e-6)
            assert np.abs(np.dot(model_state[5], mine[5])) == pytest.approx(1.0, abs=1e-6)
    sim.close()


def test_the_stand_in_hangs_from_the_flange():
    sim = BulletSim()
    arm = Arm(sim, 7, robot="iiwa")
    arm.set_angles(np.zeros(7))
    flange = sim.call(pybullet.getLinkState, arm.body, arm.link_index["lbr_iiwa_link_7"])[4]
    assert flange[2] == pytest.approx(1.261, abs=1e-6)  # 0.36 + 0.42 + 0.40 + 0.081 m
    box = np.array(sim.call(pybullet.getAABB, arm.body, arm.link_index["gripperbase"]))
    assert box[0, 2] == pytest.approx(1.261 + iiwa_urdf.FLANGE, abs=2e-3)  # on the flange
    assert ROBOTS["iiwa"].end_effector == "gripperbase"
    sim.close()
