"""n-step transitions for a replay that stores each row's next observation.

The row of step t holds r_t + γ r_{t+1} + … + γ^{k-1} r_{t+k-1}, the observation k steps on and
its discount γ^k, with k = n, or fewer where the episode ended first: every step of an episode
still gets its row, and the last k - 1 rows of an episode end at its last observation (with the
episode's terminated flag: a terminal step stops every window that reaches it).

SAC's soft target adds the entropy bonus at the bootstrap state only: the steps inside a window
count their rewards alone, as DrQ-v2 (a deterministic actor) and most n-step SAC code do.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import torch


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

    def state_dict(self) -> dict[str, Any]:
        """The waiting steps as tensors (none: empty lists), for an exact resume."""
        return {
            "obs": [torch.from_numpy(np.array(o)) for o, _, _ in self.steps],
            "action": [torch.from_numpy(a.copy()) for _, a, _ in self.steps],
            "reward": [r for _, _, r in self.steps],
        }

    def load_state_dict(
        self, state: dict[str, Any], obs_shape: tuple[int, ...], action_shape: tuple[int, ...]
    ) -> None:
        """The inverse of state_dict, refusing steps that do not fit the agent's shapes."""
        parts = list(zip(state["obs"], state["action"], state["reward"], strict=True))
        if len(parts) >= self.n:
            raise ValueError(f"an n-step window of {len(parts)} steps does not fit n={self.n}")
        for obs, action, _ in parts:
            if tuple(obs.shape) != obs_shape or tuple(action.shape) != action_shape:
                raise ValueError(
                    f"an n-step window step of obs {tuple(obs.shape)}, action "
                    f"{tuple(action.shape)} does not fit obs {obs_shape}, action {action_shape}"
                )
        self.steps = [
            (obs.cpu().numpy().copy(), action.cpu().numpy().astype(np.float32), float(reward))
            for obs, action, reward in parts
        ]
