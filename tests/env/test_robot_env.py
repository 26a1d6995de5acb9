"""Every registered robot, at each of its DoFs, runs the env's main combinations: discrete moves
from pixels, torques from the state, the point task; a robot's DoF it lacks is refused in one
line naming the robot."""

from __future__ import annotations

import numpy as np
import pytest

from pixelreach.env import PixelReachEnv
from pixelreach.sim import ROBOTS

ROBOT_DOFS = [(name, dof) for name, robot in ROBOTS.items() for dof in robot.controlled]
SETTINGS = {
    "position_pixels": {},
    "torque_state": {"control": "torque", "obs": "state"},
    "point_torque": {"task": "point", "control": "torque", "obs": "state", "reward": "potential"},
}


@pytest.mark.parametrize("setting", SETTINGS)
@pytest.mark.parametrize(("name", "dof"), ROBOT_DOFS)
def test_each_robot_steps(name, dof, setting):
    env = PixelReachEnv(robot=name, dof=dof, max_steps=5, **SETTINGS[setting])
    obs, info = env.reset(seed=0)
    rest = [ROBOTS[name].rest_pose[j] for j in ROBOTS[name].controlled[dof]]
    assert info["angles"].tolist() == rest
    n = env.action_space.n if setting == "position_pixels" else env.action_space.shape[0]
    assert n == (2 * dof if setting == "position_pixels" else dof)
    env.action_space.seed(0)
    for _ in range(5):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(reward)
        if terminated or truncated:
            break
    env.close()


def test_a_dof_the_robot_lacks_is_refused_naming_it():
    for name in ROBOTS:
        with pytest.raises(ValueError, match=rf"^dof=9 must be one of robot={name}'s dofs: "):
            PixelReachEnv(robot=name, dof=9)
