"""A tiny synthetic image env for the DQN tests: move a red dot along a line to a green goal."""

from __future__ import annotations

import gymnasium as gym
import numpy as np


class DotLineEnv(gym.Env):
    """size x size RGB frames showing ``n_cells`` cells in a row: a green goal at one end
    (drawn at random per episode) and a red dot starting in one of the inner cells
    [margin, n_cells - margin). The agent must read the goal's side from the pixels, so neither
    constant action wins more than half the episodes.

    Actions: 0 = right, 1 = left (clamped at the ends). Reaching the goal ends the episode with
    terminated=True and reward +1; after ``max_steps`` steps without it, truncated=True and 0.
    """

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(
        self, size: int = 32, n_cells: int = 8, margin: int = 2, max_steps: int = 8
    ) -> None:
        if size < n_cells or not 0 < margin < n_cells - margin:
            raise ValueError("need a pixel per cell and at least one inner start cell")
        self.size, self.n_cells = size, n_cells
        self.margin, self.max_steps = margin, max_steps
        self.observation_space = gym.spaces.Box(0, 255, (size, size, 3), np.uint8)
        self.action_space = gym.spaces.Discrete(2)
        self.render_mode = "rgb_array"
        self.cell_px = size // n_cells
        self.pos = self.goal = self.t = 0

    def _frame(self) -> np.ndarray:
        frame = np.zeros((self.size, self.size, 3), np.uint8)
        rows = slice(self.size // 3, 2 * self.size // 3)
        frame[rows, self.goal * self.cell_px : (self.goal + 1) * self.cell_px, 1] = 255
        frame[rows, self.pos * self.cell_px : (self.pos + 1) * self.cell_px, 0] = 255
        return frame

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.goal = (self.n_cells - 1) * int(self.np_random.integers(2))
        self.pos = int(self.np_random.integers(self.margin, self.n_cells - self.margin))
        self.t = 0
        return self._frame(), {}

    def step(self, action):
        step = 1 if int(action) == 0 else -1
        self.pos = int(np.clip(self.pos + step, 0, self.n_cells - 1))
        self.t += 1
        win = self.pos == self.goal
        truncated = not win and self.t >= self.max_steps
        return self._frame(), float(win), win, truncated, {"is_success": win}

    def render(self) -> np.ndarray:
        return self._frame()


class DotLineStateEnv(DotLineEnv):
    """DotLineEnv seen as a state: float32 (dot cell, goal cell) / n_cells, no frame."""

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.observation_space = gym.spaces.Box(0.0, 1.0, (2,), np.float32)

    def _frame(self) -> np.ndarray:
        return np.array([self.pos, self.goal], np.float32) / self.n_cells
