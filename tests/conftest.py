"""Shared fixtures for the env, sim and camera tests: real pybullet envs, always closed."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pixelreach  # noqa: F401  (registers PixelReach-v0)
from pixelreach.camera import gl_list, projection_matrix, to_rgb_uint8, view_matrix
from pixelreach.env import PixelReachEnv


@pytest.fixture
def make_env():
    """PixelReachEnv factory; every env it made is closed when the test ends."""
    envs: list[PixelReachEnv] = []

    def make(**kwargs) -> PixelReachEnv:
        env = PixelReachEnv(**kwargs)
        envs.append(env)
        return env

    yield make
    for env in envs:
        env.close()


@pytest.fixture
def snapshot():
    """What an env's camera sees now and where its bodies are, read without stepping anything."""

    def take(env: PixelReachEnv) -> dict:
        cam = env.camera.spec
        raw = env.sim.render(
            cam.width, cam.height, gl_list(view_matrix(cam)), gl_list(projection_matrix(cam))
        )
        angles, velocities = env.arm.read_angles()
        pos, rot = env.arm.middle_frame()
        return {
            "frame": to_rgb_uint8(raw, cam.width, cam.height),
            "angles": angles,
            "velocities": velocities,
            "middle_pos": pos,
            "middle_rot": rot,
            "tube": env.sim.body_position(env.world.tube),
        }

    return take


def assert_snapshots_equal(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def rollout(env, seed: int, steps: int, action_seed: int | None = None, options=None):
    """Frames, rewards, flags and infos of ``steps`` seeded random actions (resets included)."""
    rng = np.random.default_rng(seed if action_seed is None else action_seed)
    obs, info = env.reset(seed=seed, options=options)
    frames, rewards, flags, infos = [obs], [], [], [info]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(int(rng.integers(env.action_space.n)))
        frames.append(obs)
        rewards.append(reward)
        flags.append((terminated, truncated))
        infos.append(info)
        if terminated or truncated:
            obs, info = env.reset()
            frames.append(obs)
            infos.append(info)
    return frames, rewards, flags, infos


def assert_infos_equal(a: list[dict], b: list[dict]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert x.keys() == y.keys()
        for key in x:
            if isinstance(x[key], np.ndarray):
                np.testing.assert_array_equal(x[key], y[key], err_msg=key)
            else:
                assert x[key] == y[key], key


def assert_check_env_clean(**kwargs) -> None:
    """gymnasium's check_env on gym.make("PixelReach-v0", **kwargs) records no warning.

    check_env makes one env per declared render mode. "human" opens pybullet's GUI window, which
    needs an X server (BulletSim refuses it without DISPLAY, tests/sim/test_world.py) and allows
    one per process, so only the rgb_array mode is checked."""
    env = gym.make("PixelReach-v0", **kwargs)
    base = env.unwrapped
    assert "rgb_array" in base.metadata["render_modes"]
    base.metadata = {**base.metadata, "render_modes": ["rgb_array"]}
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(base)
        assert [str(w.message) for w in caught] == []
    finally:
        env.close()


@pytest.fixture
def helpers():
    """The plain helper functions above, for test modules (conftest is not importable by name
    once tests/ holds other packages' conftests)."""

    class H:
        rollout = staticmethod(rollout)
        assert_infos_equal = staticmethod(assert_infos_equal)
        assert_snapshots_equal = staticmethod(assert_snapshots_equal)
        assert_check_env_clean = staticmethod(assert_check_env_clean)

    return H
