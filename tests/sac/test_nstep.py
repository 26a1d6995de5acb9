"""n-step rows: the discounted sums, their cut at an episode's end, the agent's replay and the
one-step default left as it was."""

import numpy as np
import pytest
import torch

from pixelreach.sac.config import SACConfig
from pixelreach.sac.nstep import NStepWindow

from .common import make_agent, run
from .point_env import PointGoalEnv

GAMMA = 0.5  # exact in binary: the sums below compare with ==


def episode(window, rewards, terminated):
    """Push one episode of scalar observations 0, 1, ...; the rows in the order written."""
    rows = []
    for t, r in enumerate(rewards):
        last = t == len(rewards) - 1
        rows += window.push(np.array(t), np.zeros(1), r, np.array(t + 1), terminated and last, last)
    return rows


@pytest.mark.parametrize("terminated", [False, True])
def test_rows_sum_n_rewards_and_are_cut_at_the_episode_end(terminated):
    rows = episode(NStepWindow(3, GAMMA), [1.0, 2.0, 4.0, 8.0, 16.0], terminated)
    assert [int(r.obs) for r in rows] == [0, 1, 2, 3, 4]  # every step, oldest first
    assert [r.reward for r in rows] == [
        1 + 0.5 * 2 + 0.25 * 4,
        2 + 0.5 * 4 + 0.25 * 8,
        4 + 0.5 * 8 + 0.25 * 16,
        8 + 0.5 * 16,
        16.0,
    ]
    assert [int(r.next_obs) for r in rows] == [3, 4, 5, 5, 5]
    assert [r.discount for r in rows] == [0.125, 0.125, 0.125, 0.25, 0.5]
    # the terminal step stops every window that reaches it, and only those
    assert [r.terminated for r in rows] == [False, False, terminated, terminated, terminated]


def test_a_row_is_written_once_its_window_is_full():
    window = NStepWindow(3, GAMMA)
    written = [
        len(window.push(np.array(t), np.zeros(1), 1.0, np.array(t + 1), False, False))
        for t in range(4)
    ]
    assert written == [0, 0, 1, 1] and len(window.steps) == 2


def test_one_step_windows_are_one_step_transitions():
    rows = episode(NStepWindow(1, GAMMA), [3.0, 5.0], terminated=True)
    assert [(r.reward, int(r.next_obs), r.discount, r.terminated) for r in rows] == [
        (3.0, 1, 0.5, False),
        (5.0, 2, 0.5, True),
    ]


def test_the_agent_replays_n_step_rows_with_their_discounts():
    env = PointGoalEnv(max_steps=6)
    agent = make_agent("sac", env, n_step=3, gamma=GAMMA, learning_starts=100)
    obs, _ = env.reset(seed=1)
    agent.begin_episode(obs)
    states, rewards = [agent._stored(obs)], []
    for _ in range(6):  # one whole episode (the goal is not reached by chance in 6 steps)
        action = agent.act(obs)
        obs, reward, terminated, truncated, _ = env.step(action)
        agent.observe(action, reward, obs, terminated, truncated)
        states.append(agent._stored(obs))
        rewards.append(float(reward))
    assert truncated and not terminated and len(agent.replay) == 6
    r = agent.replay
    for t in range(6):
        k = min(3, 6 - t)
        expected = sum(GAMMA**i * rewards[t + i] for i in range(k))
        assert r.reward[t] == np.float32(expected) and r.discount[t] == GAMMA**k
        assert np.array_equal(r.obs[t], states[t]) and np.array_equal(r.next_obs[t], states[t + k])
    assert not r.terminated[:6].any()
    assert set(agent.replay.sample(4)) >= {"discount"}


def test_an_episode_left_unfinished_is_written_as_truncated():
    env = PointGoalEnv(max_steps=50)
    agent = make_agent("td3", env, n_step=4, learning_starts=100)
    obs, _ = run(agent, env, 5, learn=False)
    assert len(agent.replay) == 2 and len(agent.window.steps) == 3
    agent.begin_episode(env.reset(seed=3)[0])  # a new episode before this one ended
    assert len(agent.replay) == 5 and not agent.window.steps
    assert np.array_equal(agent.replay.next_obs[4], agent.replay.next_obs[2])


def test_one_step_keeps_the_papers_replay():
    agent = make_agent("sac", PointGoalEnv())
    assert agent.window is None and not hasattr(agent.replay, "discount")
    run(agent, PointGoalEnv(), 30)
    assert "discount" not in agent.replay.sample(4)


@pytest.mark.parametrize("n", [0, 101, 2.0])
def test_n_step_bounds(n):
    with pytest.raises(ValueError, match=rf"^n_step={n!r} must be a whole number in \[1, 100\]"):
        SACConfig(n_step=n).validate()


def test_a_checkpoint_keeps_n_step_and_one_step_apart():
    env = PointGoalEnv(max_steps=50)
    n_step = make_agent("sac", env, n_step=3)
    run(n_step, env, 10, learn=False)
    with pytest.raises(ValueError, match="n-step checkpoint"):
        make_agent("sac", env).load_state_dict(n_step.state_dict())
    with pytest.raises(ValueError, match="n-step checkpoint"):
        make_agent("sac", env, n_step=3).load_state_dict(make_agent("sac", env).state_dict())


def test_a_window_that_does_not_fit_is_refused():
    env = PointGoalEnv(max_steps=50)
    agent = make_agent("sac", env, n_step=3)
    run(agent, env, 10, learn=False)
    state = agent.state_dict()
    state["window"]["obs"][0] = torch.zeros(99)
    with pytest.raises(ValueError, match=r"window step of obs \(99,\)"):
        make_agent("sac", env, n_step=3).load_state_dict(state)
    with pytest.raises(ValueError, match="window of 2 steps does not fit n=2"):
        make_agent("sac", env, n_step=2).load_state_dict(agent.state_dict())
