"""What the side-by-side benchmarks share: the env wrapper that records outcomes and the time
spent stepping, SB3 models behind the act/begin_greedy_episode interface that play_greedy
drives, and Stable-Baselines3 SAC's keywords for one of our SAC configs."""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np


class Outcomes(gym.Wrapper):
    """Records each finished episode's outcome and the seconds spent in env.step (SB3 sees a
    plain env)."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.seconds = 0.0
        self.outcomes: list[str] = []

    def step(self, action):
        t0 = time.perf_counter()
        out = self.env.step(action)
        self.seconds += time.perf_counter() - t0
        if out[2] or out[3]:
            self.outcomes.append(out[4]["outcome"])
        return out


class GreedySB3:
    """An SB3 model behind the act/begin_greedy_episode interface that play_greedy drives."""

    def __init__(self, model):
        self.model = model

    def act(self, obs, greedy: bool = True):
        return self.model.predict(obs, deterministic=greedy)[0]

    def begin_greedy_episode(self) -> None:
        pass


class StackedSB3:
    """An SB3 model behind act/begin_greedy_episode, stacking frames as VecFrameStack does (oldest
    first, channels last), for the held-out episodes."""

    def __init__(self, model, k: int):
        self.model, self.k, self.stack = model, k, None

    def begin_greedy_episode(self) -> None:
        self.stack = None

    def act(self, obs, greedy: bool = True):
        if self.stack is None:  # VecFrameStack starts from zeros
            self.stack = np.zeros((*obs.shape[:-1], obs.shape[-1] * self.k), obs.dtype)
        c = obs.shape[-1]
        self.stack = np.concatenate([self.stack[..., c:], obs], axis=-1)
        return self.model.predict(self.stack, deterministic=greedy)[0]


def sb3_settings(a) -> dict:
    """SB3 SAC's keywords for our SAC config ``a``: the same batch, widths, update rate, learning
    rate, gamma, tau, replay, random phase and entropy tuning; one CPU, no logging."""
    return {
        "learning_rate": a.lr,
        "buffer_size": a.replay_size,
        "learning_starts": a.learning_starts,
        "batch_size": a.batch_size,
        "tau": a.tau,
        "gamma": a.gamma,
        "train_freq": 1,
        "gradient_steps": a.updates_per_step,
        "ent_coef": "auto" if a.autotune else a.alpha_init,  # auto starts at 1.0, as ours
        "target_entropy": "auto" if a.target_entropy is None else a.target_entropy,
        "policy_kwargs": {"net_arch": list(a.hidden_sizes)},
        "device": "cpu",
        "verbose": 0,
    }
