"""A DQN agent whose replay is already full of render-like frames: what the learner benchmark
times, without an env or a warm-up run."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from pixelreach.dqn import DQNAgent, DQNConfig

FRAME = (64, 64, 3)
N_ACTIONS = 6  # only sizes the head; the update's cost is the trunk's


def filled_agent(
    cfg: DQNConfig, transitions: int = 400, seed: int = 0, frame: tuple = FRAME
) -> DQNAgent:
    """An agent on (H, W, C) ``frame``s whose replay holds ``transitions`` smooth random frames
    in 40-step episodes, past learning_starts, so that learn() updates at once."""
    h, w, c = frame
    space = gym.spaces.Box(0, 255, frame, np.uint8), gym.spaces.Discrete(N_ACTIONS)
    agent = DQNAgent(*space, cfg, seed=seed)
    rng = np.random.default_rng(seed)
    patches = rng.integers(0, 256, (-(-h // 8), -(-w // 8), c))
    base = np.kron(patches, np.ones((8, 8, 1)))[:h, :w].astype(np.uint8)

    def render() -> np.ndarray:  # render-like: flat patches plus a little noise
        return base + rng.integers(0, 8, frame, dtype=np.uint8)

    agent.replay.add_first(render())
    for i in range(transitions):
        end = i % 40 == 39
        agent.replay.add(int(rng.integers(N_ACTIONS)), float(rng.random()), render(), end, False)
        if end:
            agent.replay.add_first(render())
    agent.steps = max(agent.steps, cfg.learning_starts)
    return agent
