"""SAC and TD3 learn a small continuous control task they have never seen, in seconds."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from .common import AGENTS, mean_final_distance, run
from .point_env import PixelPointEnv, PointGoalEnv


def test_point_env_passes_the_gymnasium_checker():
    env = PointGoalEnv()
    check_env(env, skip_render_check=True)
    a, _ = env.reset(seed=3)
    b, _ = PointGoalEnv().reset(seed=3)
    assert np.array_equal(a, b)


def test_point_env_rewards_the_distance_and_terminates_at_the_goal():
    env = PointGoalEnv()
    env.reset(seed=0)
    env.pos[:] = [0.0, 0.0]
    env.goal[:] = [0.2, 0.0]
    _, reward, terminated, truncated, _ = env.step(np.array([0.5, 0.0]))  # moves 0.125
    assert reward == pytest.approx(-0.075) and not (terminated or truncated)
    _, reward, terminated, _, _ = env.step(np.array([0.3, 0.0]))  # 0.2 (+-float32)
    assert terminated and reward == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("kind", sorted(AGENTS))
def test_learns_to_reach_far_beyond_random(kind):
    """One seed, with a bar far from what any run measured: on an AMD EPYC (Zen 5), seeds 0-4
    ended 0.07-0.10 from the goal (SAC) and 0.03-0.07 (TD3), and seed 0 stayed in that range
    under five OpenBLAS and torch kernel settings; staying still or acting at random ends > 0.7."""
    env = PointGoalEnv()
    rng = np.random.default_rng(0)
    baselines = {
        "random": mean_final_distance(env, lambda obs: rng.uniform(-1, 1, 2)),
        "stay": mean_final_distance(env, lambda obs: np.zeros(2)),
    }
    assert min(baselines.values()) > 0.7, baselines
    agent_cls, cfg_cls = AGENTS[kind]
    cfg = cfg_cls(
        hidden_sizes=(64, 64), batch_size=64, learning_starts=200, replay_size=10_000, lr=1e-3
    )
    agent = agent_cls(env.observation_space, env.action_space, cfg, seed=0)
    run(agent, env, 1200, seed=1)
    learned = mean_final_distance(env, lambda obs: agent.act(obs, greedy=True))
    # one step moves at most 0.25 per axis: 0.2 means the goal was reached, not approached
    assert learned < 0.2, (learned, baselines)


@pytest.mark.slow
@pytest.mark.parametrize("kind", sorted(AGENTS))
def test_learns_from_frames_alone(kind):
    """The same task seen as 32 x 32 frames (PixelPointEnv): the encoder must find the point
    and the goal. One seed, 4,000 steps; measured on an AMD EPYC (AVX2), SAC seeds 0 and 1
    ended 0.53 (3,000 steps) and 0.29 (4,000) from the goal and TD3 seed 0 0.58 (3,000), where
    acting at random ends 0.86 and staying still 0.96."""
    env = PixelPointEnv()
    agent_cls, cfg_cls = AGENTS[kind]
    cfg = cfg_cls(
        hidden_sizes=(64, 64),
        batch_size=32,
        learning_starts=200,
        replay_size=4000,
        lr=1e-3,
        feature_dim=32,
        augment_shift=2,
    )
    agent = agent_cls(env.observation_space, env.action_space, cfg, seed=1)
    run(agent, env, 4000, seed=1)

    def greedy(obs):
        return agent.act(obs, greedy=True)

    assert mean_final_distance(env, greedy) < 0.5
