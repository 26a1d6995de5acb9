"""A tiny synthetic continuous-control env for the SAC/TD3 tests: steer a point to a goal."""

from __future__ import annotations

import gymnasium as gym
import numpy as np


class PointGoalEnv(gym.Env):
    """A point in [-1, 1]^dim must reach a goal drawn uniformly per episode.

    Observation: (position, goal), float32 of length 2 * dim. Action in [-1, 1]^dim moves the
    point by ``speed * action`` (clamped to the box). Reward: minus the distance to the goal
    after the move. Coming within ``radius`` of the goal ends the episode (terminated); after
    ``max_steps`` steps it is truncated. A policy that ignores the goal ends, on average, about
    as far from it as two random points in the box are apart (about 1 for dim = 2).
    """

    metadata = {"render_modes": []}

    def __init__(
        self, dim: int = 2, speed: float = 0.25, radius: float = 0.05, max_steps: int = 16
    ) -> None:
        self.dim, self.speed, self.radius, self.max_steps = dim, speed, radius, max_steps
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (2 * dim,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (dim,), np.float32)
        self.pos = np.zeros(dim, np.float32)
        self.goal = np.zeros(dim, np.float32)
        self.t = 0

    def _obs(self) -> np.ndarray:
        return np.concatenate([self.pos, self.goal]).astype(np.float32)

    @property
    def distance(self) -> float:
        return float(np.linalg.norm(self.pos - self.goal))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.pos = self.np_random.uniform(-1.0, 1.0, self.dim).astype(np.float32)
        self.goal = self.np_random.uniform(-1.0, 1.0, self.dim).astype(np.float32)
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        action = np.clip(np.asarray(action, np.float32), -1.0, 1.0)
        self.pos = np.clip(self.pos + self.speed * action, -1.0, 1.0).astype(np.float32)
        self.t += 1
        distance = self.distance
        terminated = distance < self.radius
        truncated = not terminated and self.t >= self.max_steps
        return self._obs(), -distance, terminated, truncated, {"distance": distance}


class PixelPointEnv(gym.ObservationWrapper):
    """PointGoalEnv seen by a camera: a 32 x 32 RGB frame with the point as a red 3 x 3 square
    and the goal as a green one (uint8), nothing else; the smallest frame the conv trunk takes
    is 29 x 29."""

    SIDE = 32

    def __init__(self, **kwargs) -> None:
        super().__init__(PointGoalEnv(dim=2, **kwargs))
        self.observation_space = gym.spaces.Box(0, 255, (self.SIDE, self.SIDE, 3), np.uint8)

    def observation(self, obs: np.ndarray) -> np.ndarray:
        frame = np.zeros((self.SIDE, self.SIDE, 3), np.uint8)
        for xy, channel in ((obs[:2], 0), (obs[2:], 1)):
            col, row = np.round((xy + 1.0) / 2.0 * (self.SIDE - 3)).astype(int)
            frame[row : row + 3, col : col + 3, channel] = 255
        return frame

    @property
    def distance(self) -> float:
        return self.env.distance
