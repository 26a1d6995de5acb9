"""Seeded rollouts of the env against golden data, in two ways.

- Bit for bit: the digest of a 200-step seeded random rollout equals the one the reference code
  computed on a machine whose numeric kernels compute what this one's do (tests/golden/). A
  machine with unrecorded kernels skips this; `make golden` records it.
- The behaviour guard: the same rollout against the committed reference trajectory, within
  tolerances that rounding stays far inside (tests/golden/guard.py). It never skips."""

import pytest

import pixelreach.env.rewards as rewards_module
from pixelreach.env import PixelReachEnv
from tests.golden.guard import env_mismatches
from tests.golden.sets import golden_digests
from tests.golden.trajectories import ENV_CONFIGS, env_digest, env_rollout


@pytest.fixture(scope="module")
def guard():
    from tests.golden.record import GUARD
    from tests.golden.trajectories import load_guard

    return load_guard(GUARD)["env"]


def rollout(name: str) -> list[dict]:
    env = PixelReachEnv(**ENV_CONFIGS[name])
    try:
        return env_rollout(env)
    finally:
        env.close()


@pytest.mark.parametrize("name", list(ENV_CONFIGS))
def test_seeded_rollout_is_bit_identical(name):
    assert env_digest(rollout(name)) == golden_digests("env")[name]


@pytest.mark.parametrize("name", list(ENV_CONFIGS))
def test_seeded_rollout_matches_the_reference_behaviour(name, guard):
    assert env_mismatches(rollout(name), guard[name]) == []


def test_the_guard_sees_a_small_change_of_the_reward(guard, monkeypatch):
    """A report reward higher by 1e-4 per step, far below anything a plot would show."""
    exponential = rewards_module.exponential_reward
    monkeypatch.setattr(rewards_module, "exponential_reward", lambda *a: exponential(*a) + 1e-4)
    problems = env_mismatches(rollout("default"), guard["default"])
    assert len(problems) == 1 and problems[0].startswith("reward at record 1:"), problems
