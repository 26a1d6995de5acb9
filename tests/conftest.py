"""Shared fixtures for the env, sim and camera tests: real pybullet envs, always closed."""

from __future__ import annotations

import numpy as np
import pytest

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
        cam = env.camera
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


@pytest.fixture
def helpers():
    """The plain helper functions above, for test modules (conftest is not importable by name
    once tests/ holds other packages' conftests)."""

    class H:
        rollout = staticmethod(rollout)
        assert_infos_equal = staticmethod(assert_infos_equal)
        assert_snapshots_equal = staticmethod(assert_snapshots_equal)

    return H
