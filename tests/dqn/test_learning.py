"""The agent learns an image task it has never heard of, on CPU, in seconds."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from pixelreach.dqn import DQNAgent, DQNConfig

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
        self.agent.begin_greedy_episode()  # evaluation: nothing goes to the replay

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


SEEDS = range(5)


@pytest.mark.parametrize(
    "cfg, steps",
    [  # the report's hyperparameters, feed-forward and recurrent
        # slow with the others: 50 s of the default suite's one core, and SAC's learning test
        # (tests/sac/test_learning.py) keeps a learner in the default suite
        pytest.param(DQNConfig(replay_size=3000), 1800, marks=pytest.mark.slow),
        pytest.param(DQNConfig(replay_size=3000, batch_norm=False), 1800, marks=pytest.mark.slow),
        pytest.param(DQNConfig(replay_size=3000, use_lstm=True), 1200, marks=pytest.mark.slow),
    ],
    ids=["report-defaults", "no-batch-norm", "report-defaults-lstm"],
)
def test_dqn_learns_the_fake_env_far_beyond_random(cfg, steps):
    """The median greedy success of 5 seeds is at least 0.85; no fixed policy passes 0.6.

    One seed is not a claim: another machine's kernels round differently and so train another
    run, equally valid. Measured on an AMD EPYC (Zen 5), seeds 0-14: report-defaults reached
    >= 0.9 on 13 of 15 (the others 0.65, 0.90), no-batch-norm on 12 of 15 (0.44, 0.63, 0.90),
    the LSTM 1.0 on seeds 0-4;
    seed 0 gave 1.0 for both under five OpenBLAS and torch kernel settings. The median of 5 falls
    below 0.85 only if 3 of 5 seeds do."""
    env = DotLineEnv()
    rng = np.random.default_rng(0)
    baselines = {
        "random": success_rate(env, Fixed(lambda: int(rng.integers(2))), episodes=200),
        "always right": success_rate(env, Fixed(lambda: 0)),
        "always left": success_rate(env, Fixed(lambda: 1)),
    }
    assert max(baselines.values()) <= 0.6, baselines
    learned = []
    for seed in SEEDS:
        agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=seed)
        run(agent, env, steps, seed=seed + 1)
        learned.append(success_rate(env, Greedy(agent)))
    assert np.median(learned) >= 0.85, (learned, baselines)
