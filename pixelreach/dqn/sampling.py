"""The DQN's batches with the optional components: frame stacks and n-step returns read from
the replay's once-stored slots (rl/stacks.py), priorities, random shifts."""

from __future__ import annotations

import numpy as np

from pixelreach.dqn.config import DQNConfig
from pixelreach.dqn.per import PrioritizedReplay
from pixelreach.rl.frames import random_shift
from pixelreach.rl.replay import ReplayMemory
from pixelreach.rl.stacks import discount_powers, n_step_returns, stacks_at


def build_batch(
    replay: ReplayMemory, slots: np.ndarray, frame_stack: int, n_step: int, gamma: float
) -> dict[str, np.ndarray]:
    """ReplayMemory.sample's keys for the given transition slots, with stacked frames and
    n-step rewards, plus ``discount`` (B,) float32, the bootstrap factor (0 when terminated)."""
    powers = discount_powers(gamma, n_step, by_pow=False)
    reward, discount, boot, terminated = n_step_returns(replay, slots, n_step, powers)
    return {
        "obs": stacks_at(replay, slots, frame_stack),
        "action": replay.action[slots],
        "reward": reward,
        "next_obs": stacks_at(replay, boot, frame_stack),
        "terminated": terminated,
        "discount": np.where(terminated, np.float32(0), discount),
    }


def uses_components(cfg: DQNConfig) -> bool:
    """Whether a batch needs component_batch: stacks, n-step returns, shifts or priorities."""
    return cfg.frame_stack > 1 or cfg.n_step > 1 or cfg.augment_shift > 0 or cfg.prioritized


def component_batch(
    replay: ReplayMemory, cfg: DQNConfig, rng: np.random.Generator, per_beta: float
) -> dict[str, np.ndarray]:
    """A batch with the optional components: stacked frames and n-step returns from the stored
    slots, drawn uniformly or by priority (importance exponent ``per_beta``), then randomly
    shifted."""
    if isinstance(replay, PrioritizedReplay):
        slots, weight = replay.sample_prioritized(cfg.batch_size, per_beta)
    else:
        slots, weight = replay._sample_valid(cfg.batch_size), None
    batch = build_batch(replay, slots, cfg.frame_stack, cfg.n_step, cfg.gamma)
    if weight is not None:
        batch["weight"], batch["slots"] = weight, slots
    if cfg.augment_shift > 0:  # s and s' independently, as DrQ does
        batch["obs"] = random_shift(batch["obs"], cfg.augment_shift, rng)
        batch["next_obs"] = random_shift(batch["next_obs"], cfg.augment_shift, rng)
    return batch
