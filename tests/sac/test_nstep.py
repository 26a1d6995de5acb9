"""n-step rows, read from the shared replay at sample time (rl/stacks.py): the discounted sums,
their cut at an episode's end, the agent's rows and the one-step default left as it was."""

import numpy as np
import pytest

from pixelreach.rl.replay import ReplayMemory
from pixelreach.rl.stacks import row_batch
from pixelreach.sac.config import SACConfig

from .common import make_agent, run
from .point_env import PointGoalEnv

GAMMA = 0.5  # exact in binary: the sums below compare with ==


def all_rows(replay: ReplayMemory, n: int, gamma: float = GAMMA) -> dict[str, np.ndarray]:
    """Every row held, oldest first, as the agent's batches read them."""
    return row_batch(replay, 0, 1, n, gamma, slots=replay.row_slots())


def episode(n: int, rewards, terminated: bool) -> tuple[ReplayMemory, list[int]]:
    """One episode of scalar observations 0, 1, ...; the rows held after each step."""
    replay = ReplayMemory(
        50, (1,), np.random.default_rng(0), dtype=np.float32, reward_dtype=np.float64,
        action_shape=(1,), action_dtype=np.float32, rows=True, window=n,
    )  # fmt: skip
    replay.add_first(np.zeros(1, np.float32))
    held = []
    for t, r in enumerate(rewards):
        last = t == len(rewards) - 1
        replay.add(np.zeros(1), r, np.full(1, t + 1, np.float32), terminated and last, last)
        held.append(len(replay))
    return replay, held


@pytest.mark.parametrize("terminated", [False, True])
def test_rows_sum_n_rewards_and_are_cut_at_the_episode_end(terminated):
    replay, _ = episode(3, [1.0, 2.0, 4.0, 8.0, 16.0], terminated)
    rows = all_rows(replay, 3)
    assert rows["obs"][:, 0].tolist() == [0, 1, 2, 3, 4]  # every step, oldest first
    assert rows["reward"].tolist() == [
        1 + 0.5 * 2 + 0.25 * 4,
        2 + 0.5 * 4 + 0.25 * 8,
        4 + 0.5 * 8 + 0.25 * 16,
        8 + 0.5 * 16,
        16.0,
    ]
    assert rows["next_obs"][:, 0].tolist() == [3, 4, 5, 5, 5]
    assert rows["discount"].tolist() == [0.125, 0.125, 0.125, 0.25, 0.5]
    # the terminal step stops every window that reaches it, and only those
    assert rows["terminated"].tolist() == [False, False, terminated, terminated, terminated]


def test_a_row_is_sampleable_once_its_window_is_full():
    replay, held = episode(3, [1.0] * 4 + [1.0], terminated=False)
    assert held == [0, 0, 1, 2, 5]  # the episode's end releases the waiting rows


def test_one_step_rows_are_one_step_transitions():
    replay, _ = episode(1, [3.0, 5.0], terminated=True)
    rows = all_rows(replay, 1)
    assert "discount" not in rows  # one step: the agent discounts by gamma itself
    assert rows["reward"].tolist() == [3.0, 5.0] and rows["next_obs"][:, 0].tolist() == [1, 2]
    assert rows["terminated"].tolist() == [False, True]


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
    rows = all_rows(agent.replay, 3)
    for t in range(6):
        k = min(3, 6 - t)
        expected = sum(GAMMA**i * rewards[t + i] for i in range(k))
        assert rows["reward"][t] == np.float32(expected) and rows["discount"][t] == GAMMA**k
        assert np.array_equal(rows["obs"][t], states[t])
        assert np.array_equal(rows["next_obs"][t], states[t + k])
    assert not rows["terminated"].any()
    assert set(agent._sample()) >= {"discount"}


def test_an_episode_left_unfinished_is_written_as_truncated():
    env = PointGoalEnv(max_steps=50)
    agent = make_agent("td3", env, n_step=4, learning_starts=100)
    obs, _ = run(agent, env, 5, learn=False)
    assert len(agent.replay) == 2 and len(agent.replay._waiting) == 3
    agent.begin_episode(env.reset(seed=3)[0])  # a new episode before this one ended
    assert len(agent.replay) == 5 and not agent.replay._waiting
    rows = all_rows(agent.replay, 4, agent.cfg.gamma)
    assert np.array_equal(rows["next_obs"][4], rows["next_obs"][2])  # the frame it stopped at
    assert rows["discount"][4] == np.float32(agent.cfg.gamma) and not rows["terminated"].any()


def test_one_step_keeps_the_papers_replay():
    agent = make_agent("sac", PointGoalEnv())
    assert agent.replay.window == 1
    run(agent, PointGoalEnv(), 30)
    assert "discount" not in agent._sample()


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


def test_waiting_steps_resume_with_the_replay_and_another_window_is_refused():
    env = PointGoalEnv(max_steps=50)
    agent = make_agent("sac", env, n_step=3)
    run(agent, env, 10, learn=False)
    state = agent.state_dict()
    clone = make_agent("sac", env, n_step=3)
    clone.load_state_dict(state)
    assert clone.replay._waiting == agent.replay._waiting and len(agent.replay._waiting) == 2
    with pytest.raises(ValueError, match="n-step checkpoint of agent.n_step=3"):
        make_agent("sac", env, n_step=2).load_state_dict(state)
