"""Frozen reference: the SAC/TD3 replay as it was before issue 38 (main at 72e26f0), which
stored each row's whole obs and next_obs stacks, its n-step window and its frame stacks. Test
code only: the new slot replay must give the same draws and batches until it wraps.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class ReplayBuffer:
    """Fixed-capacity ring of transitions; the oldest row is overwritten once full."""

    def __init__(
        self,
        capacity: int,
        obs_shape: tuple[int, ...],
        action_shape: tuple[int, ...],
        rng: np.random.Generator,
        dtype: np.dtype | type = np.float32,
        discounts: bool = False,
    ) -> None:
        if capacity < 1:
            raise ValueError(f"capacity={capacity!r} must be >= 1")
        self.capacity = int(capacity)
        self.obs_shape = tuple(int(d) for d in obs_shape)
        self.action_shape = tuple(int(d) for d in action_shape)
        self.rng = rng  # shared with the owner, who also saves its state
        self.obs = np.zeros((self.capacity, *self.obs_shape), dtype)  # uint8 for frames
        self.action = np.zeros((self.capacity, *self.action_shape), np.float32)
        self.reward = np.zeros(self.capacity, np.float32)
        self.next_obs = np.zeros_like(self.obs)
        self.terminated = np.zeros(self.capacity, bool)  # the bootstrap mask; truncation isn't
        # the per-row arrays, as sampled and checkpointed; with discounts, gamma ** (the steps
        # to next_obs) of each row, for rows that span several steps (n-step)
        self.arrays: tuple[str, ...] = ("obs", "action", "reward", "next_obs", "terminated")
        if discounts:
            self.discount = np.zeros(self.capacity, np.float32)
            self.arrays += ("discount",)
        self._cursor = 0  # the row the next add() writes
        self._size = 0  # rows holding a transition

    def __len__(self) -> int:
        return self._size

    def add(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        discount: float | None = None,
    ) -> None:
        """One row; ``discount`` exactly when the buffer was built with discounts."""
        if (discount is None) == ("discount" in self.arrays):
            raise ValueError("a row's discount is given exactly when the replay has discounts")
        k = self._cursor
        if discount is not None:
            self.discount[k] = discount
        self.obs[k] = obs
        self.action[k] = action
        self.reward[k] = reward
        self.next_obs[k] = next_obs
        self.terminated[k] = bool(terminated)
        self._cursor = (k + 1) % self.capacity
        self._size = min(self._size + 1, self.capacity)

    def sample(self, batch: int) -> dict[str, np.ndarray]:
        """``batch`` rows drawn uniformly with replacement: obs/next_obs (B, *obs_shape),
        action (B, *action_shape) float32, reward (B,) float32, terminated (B,) bool, and with
        discounts discount (B,) float32."""
        if self._size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        idx = self.rng.integers(0, self._size, size=batch)
        return {name: getattr(self, name)[idx] for name in self.arrays}


class Row(NamedTuple):
    obs: np.ndarray
    action: np.ndarray
    reward: float  # the discounted sum over the window
    next_obs: np.ndarray
    terminated: bool
    discount: float  # gamma ** (the window's length)


class NStepWindow:
    """The steps of the current episode whose n-step rows cannot be written yet."""

    def __init__(self, n: int, gamma: float) -> None:
        self.n, self.gamma = int(n), float(gamma)
        self.steps: list[tuple[np.ndarray, np.ndarray, float]] = []  # (obs, action, reward)

    def push(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        ended: bool,
    ) -> list[Row]:
        """Add one step; the rows it completes, oldest first: one once the window is full, and
        every waiting one when the episode ``ended`` (terminated or truncated)."""
        self.steps.append((obs, np.array(action, np.float32), float(reward)))
        if ended:
            return self.flush(next_obs, terminated)
        if len(self.steps) < self.n:
            return []
        row = self._row(0, next_obs, False)
        self.steps = self.steps[1:]
        return [row]

    def flush(self, next_obs: np.ndarray, terminated: bool = False) -> list[Row]:
        """Every waiting step's row, ending at ``next_obs``; the window is then empty."""
        rows = [self._row(j, next_obs, terminated) for j in range(len(self.steps))]
        self.steps = []
        return rows

    def _row(self, start: int, next_obs: np.ndarray, terminated: bool) -> Row:
        obs, action, _ = self.steps[start]
        rewards = [r for _, _, r in self.steps[start:]]
        ret = sum(self.gamma**i * r for i, r in enumerate(rewards))
        return Row(obs, action, ret, next_obs, bool(terminated), self.gamma ** len(rewards))


def first(frame: np.ndarray, k: int) -> np.ndarray:
    """An episode's first stack: its first frame k times (PixelInput.first)."""
    return np.concatenate([np.asarray(frame, np.uint8)] * k, axis=-1)


def then(stack: np.ndarray, frame: np.ndarray, channels: int) -> np.ndarray:
    """The stack after ``stack`` once ``frame`` arrives (PixelInput.then)."""
    return np.concatenate([stack[..., channels:], np.asarray(frame, np.uint8)], axis=-1)


class ReferenceAgentReplay:
    """The old OffPolicyAgent's storing path (begin_episode / observe), without the networks."""

    def __init__(self, capacity, frame_shape, action_shape, rng, n_step, gamma, frame_stack):
        self.pixels = len(frame_shape) == 3
        self.k, self.channels = frame_stack, frame_shape[-1]
        shape = (*frame_shape[:-1], frame_shape[-1] * frame_stack) if self.pixels else frame_shape
        dtype = np.uint8 if self.pixels else np.float32
        self.replay = ReplayBuffer(capacity, shape, action_shape, rng, dtype, n_step > 1)
        self.window = NStepWindow(n_step, gamma) if n_step > 1 else None
        self._obs = None

    def _stored(self, obs, previous=None):
        if not self.pixels:
            return np.array(obs, dtype=np.float32)
        return first(obs, self.k) if previous is None else then(previous, obs, self.channels)

    def begin_episode(self, obs):
        for row in self.window.flush(self._obs) if self.window else ():
            self.replay.add(*row)
        self._obs = self._stored(obs)

    def observe(self, action, reward, next_obs, terminated, truncated):
        next_obs = self._stored(next_obs, self._obs)
        ended = terminated or truncated
        if self.window:
            for row in self.window.push(self._obs, action, reward, next_obs, terminated, ended):
                self.replay.add(*row)
        else:
            self.replay.add(self._obs, np.asarray(action), reward, next_obs, terminated)
        self._obs = None if ended else next_obs
