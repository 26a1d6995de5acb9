"""The agent learns an image task it has never heard of, on CPU, in seconds."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from pixelreach.dqn import AgentConfig, DQNAgent

from .fake_env import DotLineEnv
from .test_agent import run


def success_rate(env: gym.Env, policy, episodes: int = 48, seed: int = 10_000) -> float:
    wins = 0
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        policy.begin(obs)
        while True:
            obs, _, terminated, truncated, _ = env.step(policy(obs))
            if terminated or truncated:
                wins += terminated
                break
    return wins / episodes


class Greedy:
    def __init__(self, agent: DQNAgent):
        self.agent = agent

    def begin(self, obs):
        self.agent.reset_hidden()  # evaluation: nothing goes to the replay

    def __call__(self, obs):
        return self.agent.act(obs, greedy=True)


class Fixed:
    def __init__(self, choose):
        self.choose = choose

    def begin(self, obs):
        pass

    def __call__(self, obs):
        return self.choose()


def test_fake_env_passes_the_gymnasium_checker():
    env = DotLineEnv()
    check_env(env, skip_render_check=True)
    a, _ = env.reset(seed=3)
    b, _ = DotLineEnv().reset(seed=3)
    assert np.array_equal(a, b)


@pytest.mark.parametrize(
    "cfg, steps, threshold",
    [  # the report's hyperparameters, feed-forward and recurrent
        (AgentConfig(replay_memory=3000), 1800, 0.9),
        (AgentConfig(replay_memory=3000, batch_norm=False), 1800, 0.9),
        pytest.param(
            AgentConfig(replay_memory=3000, use_lstm=True), 1200, 0.9, marks=pytest.mark.slow
        ),
    ],
    ids=["report-defaults", "no-batch-norm", "report-defaults-lstm"],
)
def test_dqn_learns_the_fake_env_far_beyond_random(cfg, steps, threshold):
    env = DotLineEnv()
    rng = np.random.default_rng(0)
    baselines = {
        "random": success_rate(env, Fixed(lambda: int(rng.integers(2))), episodes=200),
        "always right": success_rate(env, Fixed(lambda: 0)),
        "always left": success_rate(env, Fixed(lambda: 1)),
    }
    assert max(baselines.values()) <= 0.6, baselines
    agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=0)
    run(agent, env, steps, seed=1)
    learned = success_rate(env, Greedy(agent))
    assert learned >= threshold, (learned, baselines)
