"""Frame stacks and n-step returns, built at sampling time from the replay's once-stored slots.

Slot k holds frame s_k and the transition leaving it; its successor is slot k + 1 (see
replay.py). Nothing here is stored: a stack is k slot indices walked backwards inside one
episode, an n-step return is the rewards of up to n slots walked forwards.
"""

from __future__ import annotations

import numpy as np

from pixelreach.dqn.config import AgentConfig
from pixelreach.dqn.per import PrioritizedReplay
from pixelreach.dqn.replay import ReplayMemory
from pixelreach.rl.frames import random_shift, stack_frames


def frame_numbers(replay: ReplayMemory, slots: np.ndarray) -> np.ndarray:
    """The frame number (counted since construction) that each slot holds now."""
    newest = replay._written - 1
    return newest - (newest - np.asarray(slots)) % replay.n_slots


def stack_slots(replay: ReplayMemory, slots: np.ndarray, k: int) -> np.ndarray:
    """(B, k) slot indices of the k frames ending at ``slots``, oldest first.

    A stack never leaves its episode: before the episode's first frame that frame is repeated.
    Where the frames before it are already overwritten (only the oldest k - 1 transitions of a
    wrapped memory), the oldest frame still held is repeated the same way.
    """
    slots = np.asarray(slots)
    oldest = max(0, replay._written - replay.n_slots)
    episode = replay.episode[slots]
    cur, g = slots.copy(), frame_numbers(replay, slots)
    columns = [cur]
    for _ in range(k - 1):
        prev = (cur - 1) % replay.n_slots
        ok = (g - 1 >= oldest) & (replay.episode[prev] == episode)
        cur, g = np.where(ok, prev, cur), np.where(ok, g - 1, g)
        columns.append(cur)
    return np.stack(columns[::-1], axis=1)


def n_step_returns(
    replay: ReplayMemory, slots: np.ndarray, n: int, gamma: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """For valid transition slots: (return, discount, bootstrap slot, terminated).

    return = Σ_{i<m} γ^i r_{t+i} over the m ≤ n transitions stored before the episode ends;
    the target is return + discount · max_a Q(bootstrap frame, a), with discount γ^m, or 0
    when the episode terminated inside the m steps. Truncated episodes (and the still-open
    one) bootstrap from their last stored frame with γ^m.
    """
    ns = replay.n_slots
    cur = np.asarray(slots).copy()
    active = np.ones(len(cur), dtype=bool)
    ret = np.zeros(len(cur))
    power = np.ones(len(cur))  # γ^m for the transition at cur
    discount = np.zeros(len(cur))
    terminated = np.zeros(len(cur), dtype=bool)
    boot = (cur + 1) % ns
    for m in range(n):
        ret += np.where(active, power * replay.reward[cur], 0.0)
        term = replay.terminated[cur]
        boot = np.where(active, (cur + 1) % ns, boot)
        discount = np.where(active, np.where(term, 0.0, power * gamma), discount)
        terminated = np.where(active, term, terminated)
        if m == n - 1:
            break
        nxt = (cur + 1) % ns
        # A valid successor slot is the same episode's next transition; the episode's last
        # frame (and the pending frame) is never valid, which is where the walk stops.
        active &= ~term & replay.valid[nxt] & (replay.episode[nxt] == replay.episode[cur])
        cur = np.where(active, nxt, cur)
        power = power * gamma
    return ret.astype(np.float32), discount.astype(np.float32), boot, terminated


def build_batch(
    replay: ReplayMemory, slots: np.ndarray, frame_stack: int, n_step: int, gamma: float
) -> dict[str, np.ndarray]:
    """ReplayMemory.sample's keys for the given transition slots, with stacked frames and
    n-step rewards, plus ``discount`` (B,) float32, the bootstrap factor (0 when terminated)."""
    reward, discount, boot, terminated = n_step_returns(replay, slots, n_step, gamma)
    if frame_stack == 1:
        obs, next_obs = replay.frames[slots], replay.frames[boot]
    else:
        obs = stack_frames(replay.frames[stack_slots(replay, slots, frame_stack)])
        next_obs = stack_frames(replay.frames[stack_slots(replay, boot, frame_stack)])
    return {
        "obs": obs,
        "action": replay.action[slots],
        "reward": reward,
        "next_obs": next_obs,
        "terminated": terminated,
        "discount": discount,
    }


def uses_components(cfg: AgentConfig) -> bool:
    """Whether a batch needs component_batch: stacks, n-step returns, shifts or priorities."""
    return cfg.frame_stack > 1 or cfg.n_step > 1 or cfg.augment_shift > 0 or cfg.prioritized


def component_batch(
    replay: ReplayMemory, cfg: AgentConfig, rng: np.random.Generator, per_beta: float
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
