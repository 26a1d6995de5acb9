"""Circular replay of (obs, action, reward, next_obs, terminated) with uniform sampling: float
states, or uint8 frame stacks; and each row's discount, for n-step rows (sac/nstep.py).

Each row stores its own next_obs: vector observations are small, so storing them twice is
simpler than sharing frames across rows and costs little. A stack of frames is not small
(2 x 36 KiB a row at 64 x 64 x 9); the pixel presets size the replay to their runs.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pixelreach.rl import arrays_state, load_arrays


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

    def state_dict(self) -> dict[str, Any]:
        """A copy of the rows used so far (as torch tensors) and the cursor; not the rng."""
        # Rows [0, size) are exactly the written ones: the ring fills from row 0.
        state: dict[str, Any] = arrays_state(self, self.arrays, self._size)
        state.update(capacity=self.capacity, cursor=self._cursor, size=self._size)
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        if ("discount" in state) != ("discount" in self.arrays):
            raise ValueError(
                "a replay state with per-row discounts (agent.n_step > 1) cannot load into one "
                "without, nor the other way round"
            )
        obs_shape = tuple(state["obs"].shape[1:])
        action_shape = tuple(state["action"].shape[1:])
        dtype = str(state["obs"].dtype).removeprefix("torch.")
        if (state["capacity"], obs_shape, action_shape, dtype) != (
            self.capacity,
            self.obs_shape,
            self.action_shape,
            self.obs.dtype.name,
        ):
            raise ValueError(
                f"replay state for capacity {state['capacity']}, obs {obs_shape} {dtype}, "
                f"action {action_shape} does not fit capacity {self.capacity}, obs "
                f"{self.obs_shape} {self.obs.dtype.name}, action {self.action_shape}"
            )
        size = int(state["size"])
        load_arrays(self, self.arrays, state, size)
        self._cursor, self._size = int(state["cursor"]), size
