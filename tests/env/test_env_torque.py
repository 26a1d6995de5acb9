"""The lesson's MDP: torque control (real dynamics) and the state observation."""

import gymnasium as gym
import numpy as np
import pytest

import pixelreach  # noqa: F401  (registers PixelReach-v0)
from pixelreach.env import PixelReachEnv


def pose(*angles):
    return {"angles": np.array(angles, dtype=float)}


@pytest.mark.parametrize(
    ("control", "obs", "dof"),
    [
        ("torque", "state", 2),
        ("torque", "pixels", 2),
        ("position", "state", 2),
        ("torque", "state", 3),
        ("velocity", "state", 3),
    ],
)
def test_check_env_passes_without_warnings(control, obs, dof, helpers):
    helpers.assert_check_env_clean(control=control, obs=obs, dof=dof)


def test_spaces(make_env):
    env = make_env(control="torque", obs="state", dof=3)
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
    assert env.observation_space.shape == (3 + 3 + 3,)
    assert env.observation_space.dtype == np.float32
    assert make_env(control="torque").observation_space.dtype == np.uint8  # pixels by default


def test_state_observation_is_angles_velocities_and_tube(make_env):
    env = make_env(control="torque", obs="state", target_x=1.0)
    obs, info = env.reset(seed=0, options=pose(0.3, 0.4))
    np.testing.assert_allclose(obs, [0.3, 0.4, 0.0, 0.0, 1.0, 0.0, 0.075], atol=1e-6)
    obs, _, _, _, info = env.step(np.array([0.5, -0.5], np.float32))
    angles, velocities = env.arm.read_angles()
    np.testing.assert_allclose(obs[:2], angles, atol=1e-6)
    np.testing.assert_allclose(obs[2:4], velocities, atol=1e-5)
    assert obs[2] > 0 > obs[3]  # pushed + and -
    np.testing.assert_allclose(obs[:2], info["angles"], atol=1e-6)


def test_kinematic_state_velocity_is_the_step_mean(make_env):
    env = make_env(obs="state")
    env.reset(seed=0)
    obs, *_ = env.step(0)
    np.testing.assert_allclose(obs[:4], [0.15, 0.25, 1.5, 0.0], atol=1e-6)


def test_gravity_compensation_holds_the_arm_still(make_env):
    env = make_env(control="torque", obs="state")
    env.reset(seed=0, options=pose(1.0, 0.5))
    for _ in range(20):
        obs, _, terminated, _, _ = env.step(np.zeros(2, np.float32))
    assert not terminated
    np.testing.assert_allclose(obs[:2], [1.0, 0.5], atol=1e-4)
    limp = make_env(control="torque", obs="state", gravity_compensation=False)
    limp.reset(seed=0, options=pose(1.0, 0.5))
    obs, *_ = limp.step(np.zeros(2, np.float32))
    assert obs[0] > 1.02  # it falls toward the tube side


def test_torque_is_a_fraction_of_max_torque(make_env):
    def moved(env, action):
        env.reset(seed=0, options=pose(0.0, 0.0))
        return env.step(np.array(action, np.float32))[4]["angles"][0]

    strong = moved(make_env(control="torque", max_torque=20.0), [0.5, 0.0])
    weak = moved(make_env(control="torque", max_torque=10.0), [0.5, 0.0])
    clipped = moved(make_env(control="torque", max_torque=20.0), [3.0, 0.0])
    full = moved(make_env(control="torque", max_torque=20.0), [1.0, 0.0])
    assert weak == pytest.approx(strong / 2, rel=0.02)
    assert clipped == pytest.approx(full)


def test_torque_episode_ends_at_the_first_contact(make_env):
    env = make_env(control="torque", obs="state")
    env.reset(seed=0, options=pose(0.95, 1.3))
    for _ in range(30):  # push joint1 toward the tube
        _, reward, terminated, truncated, info = env.step(np.array([0.5, 0.3], np.float32))
        if terminated or truncated:
            break
    assert terminated and info["outcome"] == "win"
    assert env.world.touch().links  # stopped touching, not past it


def test_torque_state_round_trip(make_env):
    env = make_env(control="torque", obs="state")
    env.reset(seed=0, options=pose(0.2, 0.4))
    env.step(np.array([0.4, -0.2], np.float32))
    state = env.get_state()
    actions = [np.array(a, np.float32) for a in ([0.1, 0.1], [-0.3, 0.2], [0.0, 0.0])]
    after = [env.step(a)[0] for a in actions]
    other = make_env(control="torque", obs="state")
    other.reset(seed=3)
    other.set_state(state)
    for a, expected in zip(actions, after, strict=True):
        np.testing.assert_allclose(other.step(a)[0], expected, atol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"obs": "bogus"}, "obs"),
        ({"max_torque": 0.0}, "max_torque"),
        ({"torque_substeps": 0}, "torque_substeps"),
    ],
)
def test_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        PixelReachEnv(**kwargs).close()
