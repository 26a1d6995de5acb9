"""env.state_offset: the state also shows the target minus the part that must reach it."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env


@pytest.mark.parametrize(
    "kwargs",
    [
        {"dof": 3, "target_placement": "annulus"},
        {"task": "point", "control": "torque", "reward": "shaped"},
    ],
    ids=["tube-annulus", "point"],
)
def test_the_offset_is_the_target_minus_the_reach_point(make_env, kwargs):
    plain = make_env(obs="state", **kwargs)
    env = make_env(obs="state", state_offset=True, **kwargs)
    assert env.observation_space.shape == (plain.observation_space.shape[0] + 3,)
    assert env.observation_space.shape == (env.cfg.state_size,)
    obs, _ = env.reset(seed=3)
    base, _ = plain.reset(seed=3)
    np.testing.assert_array_equal(obs[:-3], base)  # the rest is the lesson's state
    for _ in range(5):
        obs, *_ = env.step(env.action_space.sample())
        want = np.subtract(env.task.target(), env.task.reach_point())
        np.testing.assert_allclose(obs[-3:], want, rtol=0, atol=1e-6)


def test_an_env_with_the_offset_passes_the_gymnasium_checker(make_env):
    check_env(make_env(obs="state", state_offset=True), skip_render_check=True)


def test_an_offset_without_a_state_is_refused_not_ignored(make_env):
    with pytest.raises(ValueError, match=r"^state_offset=True needs obs=state$"):
        make_env(state_offset=True)
