"""Helpers shared by the SAC/TD3 tests: small agents and a training loop like the runner's."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from pixelreach.sac import SACAgent, SACConfig, TD3Agent, TD3Config

from .point_env import PixelPointEnv, PointGoalEnv

AGENTS = {"sac": (SACAgent, SACConfig), "td3": (TD3Agent, TD3Config)}
SMALL = {"hidden_sizes": (32, 32), "batch_size": 16, "learning_starts": 20, "replay_size": 500}
# From pixels, also: a stack, a shift and a narrow encoder output
PIXELS = {"frame_stack": 2, "augment_shift": 2, "feature_dim": 8}
ENVS = {"state": PointGoalEnv, "pixels": PixelPointEnv}


def make_agent(kind: str, env: gym.Env | None = None, seed: int = 0, **cfg):
    env = env or PointGoalEnv()
    agent_cls, cfg_cls = AGENTS[kind]
    small = SMALL | (PIXELS if env.observation_space.dtype == np.uint8 else {})
    return agent_cls(
        env.observation_space, env.action_space, cfg_cls(**{**small, **cfg}), seed=seed
    )


def run(agent, env: gym.Env, steps: int, seed: int = 0, obs=None, learn: bool = True):
    """``steps`` agent steps as the runner takes them; starts a new episode unless ``obs``
    continues one. Returns the last observation and the learn() results."""
    if obs is None:
        obs, _ = env.reset(seed=seed)
        agent.begin_episode(obs)
    results = []
    for _ in range(steps):
        action = agent.act(obs)
        obs, reward, terminated, truncated, _ = env.step(action)
        agent.observe(action, reward, obs, terminated, truncated)
        if learn:
            results.append(agent.learn())
        if terminated or truncated:
            obs, _ = env.reset()
            agent.begin_episode(obs)
    return obs, results


def mean_final_distance(env: PointGoalEnv, policy, episodes: int = 30, seed: int = 10_000):
    """Mean distance to the goal at the end of ``episodes`` evaluation episodes."""
    final = []
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        while True:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            if terminated or truncated:
                final.append(info["distance"])
                break
    return float(np.mean(final))
