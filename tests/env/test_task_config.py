"""The new tasks and placements under gymnasium's checker, and every bad value refused in one
line that names its key."""

import numpy as np
import pytest

from pixelreach.checks import ConfigError
from pixelreach.env import PixelReachEnv

ANNULUS = {"target_placement": "annulus", "dof": 3}


@pytest.mark.parametrize(
    "kwargs",
    [
        {"task": "point", "reward": "potential", "control": "torque", "obs": "state"},
        {"task": "point", "reward": "sparse", "control": "torque", "obs": "state", "dof": 3},
        {"task": "point", "reward": "shaped", "reach_ends_episode": False, "obs": "state"},
        {"task": "point", "reward": "misshaped", "control": "torque", "action_penalty": 0.1},
        {"target_speed": 0.3},
        {**ANNULUS, "base_limit": 1.6, "target_angle_range": [-1.5, 1.5]},
        {**ANNULUS, "camera2": {}},
        {"camera2": {}, "target_randomize": True, "sim_gap": "mild"},
        {**ANNULUS, "control": "torque", "obs": "state"},
    ],
)
def test_check_env_passes_without_warnings(kwargs, helpers):
    helpers.assert_check_env_clean(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "key", "says"),
    [
        ({"task": "reach"}, "task", "must be one of tube, point"),
        ({"task": "point"}, "reward", "is not for task=point"),
        ({"goal_tolerance": 0.0}, "goal_tolerance", "must be in (0"),
        ({"goal_tolerance": -0.1}, "goal_tolerance", "must be in (0"),
        ({"goal_radius_range": [0.5, 1.2]}, "goal_radius_range", "outside the arm's reach"),
        ({"goal_radius_range": [1.2, 1.6]}, "goal_radius_range", "outside the arm's reach"),
        ({"goal_angle_range": [-0.6, 1.0]}, "goal_angle_range", "outside the arm's reach"),
        ({"goal_angle_range": [1.0, 0.5]}, "goal_angle_range", "lo <= hi"),
        (
            {"task": "point", "reward": "sparse", "goal_angle_range": [0.3, 2.2]},
            "goal_angle_range",
            "below ground_z",
        ),
        ({"target_speed": -0.1}, "target_speed", "must be in [0.0, 10.0]"),
        ({"target_speed": float("nan")}, "target_speed", "finite"),
        ({"target_placement": "disc"}, "target_placement", "line, annulus"),
        ({"target_placement": "annulus"}, "target_placement", "needs dof=3"),
        ({**ANNULUS, "target_speed": 0.2}, "target_speed", "target_placement=line"),
        ({**ANNULUS, "target_angle_range": [-1.0, 1.0]}, "target_angle_range", "±base_limit"),
        ({"target_radius_range": [0.3, 1.0]}, "target_radius_range", "outside the arm's reach"),
        ({"target_x_range": [0.9, 1.7]}, "target_x_range", "outside the arm's reach"),
        ({"target_x_range": (1.3, 0.9)}, "target_x_range", "lo <= hi"),
        ({"target_x": 1.6}, "target_x", "outside the arm's reach"),
        ({"base_limit": 0.0}, "base_limit", "must be in (0"),
        ({"base_limit": 4.0}, "base_limit", "must be in (0"),
        ({"camera2": {"width": 32}}, "camera2.width", "must equal camera.width=64"),
        ({"camera2": {"fov": 0.5}}, "camera2.fov", "must be in [1, 170]"),
        ({"step_seconds": 0.0}, "step_seconds", "must be in (0"),
        ({"control": "torque", "step_seconds": 0.5}, "step_seconds", "physics step"),
        ({"action_penalty": -1.0}, "action_penalty", "must be in [0.0"),
    ],
)
def test_bad_values_are_refused_in_one_line(kwargs, key, says):
    with pytest.raises(ValueError) as err:
        PixelReachEnv(**kwargs).close()
    message = str(err.value)
    assert message.startswith(f"{key}=") and says in message and "\n" not in message
    assert isinstance(err.value, ConfigError) or key.startswith("camera2.")


def test_top_camera_defaults_and_stacked_space(make_env):
    env = make_env(camera2={})
    assert env.cfg.camera2.eye == [0.0, 0.0, 3.6] and env.cfg.camera2.up == [1.0, 0.0, 0.0]
    assert env.observation_space.shape == (64, 64, 6)
    obs, _ = env.reset(seed=0)
    single, _ = make_env().reset(seed=0)
    np.testing.assert_array_equal(obs[..., :3], single)  # the first camera's channels as ever
