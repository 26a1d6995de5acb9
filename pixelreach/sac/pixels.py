"""What an off-policy agent adds to learn from frames: the stacks it acts on, the encoder and
its target copy, and DrQ's random shift of the replayed frames.

The replay stores each frame once (rl/replay.py) and rebuilds the stacks when sampling: uint8
(H, W, k·C), oldest frame first, the same stacks the agent acts on (rl/frames.FrameStack); an
episode's first stack repeats its first frame.
"""

from __future__ import annotations

import copy
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from pixelreach import checks
from pixelreach.rl import polyak_update
from pixelreach.rl.frames import FrameStack, live_fraction, random_shift, to_input
from pixelreach.sac.config import PIXELS_ONLY, OffPolicyConfig
from pixelreach.sac.encoder import PixelEncoder


def is_frames(space: gym.Space) -> bool:
    """A uint8 (H, W, C) Box: camera frames."""
    return isinstance(space, gym.spaces.Box) and space.dtype == np.uint8 and len(space.shape) == 3


def check_env(cfg: OffPolicyConfig, env: Any) -> None:
    """The pixel fields against the env's observation (OffPolicyAgent.check_env). A shift
    within its bound (16) is always less than a frame's side (at least 29, the trunk's)."""
    if env.obs != "pixels":
        for key, default in PIXELS_ONLY.items():
            value = getattr(cfg, key)
            checks.require(f"agent.{key}", value, value == default, "needs env.obs=pixels")


class PixelInput:
    """The frame stack and the encoders of one agent on (H, W, C) uint8 frames."""

    def __init__(
        self, frame_shape: tuple[int, ...], cfg: OffPolicyConfig, device: torch.device
    ) -> None:
        h, w, c = frame_shape
        self.channels, self.cfg, self.device = int(c), cfg, device
        self.stack_shape = (int(h), int(w), int(c) * cfg.frame_stack)
        encoder = PixelEncoder((self.stack_shape[2], h, w), cfg.feature_dim, cfg.encoder_activation)
        self.encoder = encoder.to(device, memory_format=torch.channels_last)
        self.encoder_target = copy.deepcopy(self.encoder).requires_grad_(False)
        self.stack = FrameStack(cfg.frame_stack)  # the training episode's, as the replay's
        self.greedy = FrameStack(cfg.frame_stack)  # a greedy episode's own, stored nowhere
        self.live: torch.Tensor | None = None  # live_fraction of the last replayed batch

    def modules(self) -> dict[str, torch.nn.Module]:
        return {"encoder": self.encoder, "encoder_target": self.encoder_target}

    # ----------------------------------------------------------------- stacks

    def training_stack(self, frame: np.ndarray, open_episode: bool) -> np.ndarray:
        """What an exploring act() reads: the training stack, whose newest frame must be
        ``frame``, the one begin_episode() or observe() stored last (so acting and the replay
        see one stack)."""
        newest = self.stack.newest
        if not open_episode or newest is None or not np.array_equal(newest, frame):
            raise RuntimeError(
                "a training act(obs) from pixels needs obs to be the frame that begin_episode() "
                "or observe() stored last"
            )
        return self.stack.current

    def greedy_stack(self, frame: np.ndarray) -> np.ndarray:
        """The stack of a greedy episode with ``frame`` newest."""
        return self.greedy.push(np.asarray(frame, np.uint8))

    def reset(self) -> None:
        self.greedy.reset()

    # --------------------------------------------------------------- encoding

    def encode(self, stacks: np.ndarray, encoder: torch.nn.Module | None = None) -> torch.Tensor:
        """(N, H, W, k·C) uint8 stacks -> (N, feature_dim) features, through ``encoder`` (the
        online encoder when None); the caller's grad mode decides whether a graph is kept."""
        return (self.encoder if encoder is None else encoder)(self._frames(stacks))

    def _frames(self, stacks: np.ndarray) -> torch.Tensor:
        """(N, H, W, k·C) uint8 stacks -> float (N, k·C, H, W) in [0, 1] on the device."""
        return to_input(np.ascontiguousarray(stacks), self.device, scale=True)

    def features(
        self, obs: np.ndarray, next_obs: np.ndarray, rng: np.random.Generator
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """A replayed batch's features: s through the online encoder, keeping its graph for the
        critic's loss, and s' through the target encoder; each frame shifted first (DrQ),
        s and s' independently, from the agent's rng."""
        shift = self.cfg.augment_shift
        obs, next_obs = random_shift(obs, shift, rng), random_shift(next_obs, shift, rng)
        with torch.enable_grad():
            hidden = self.encoder.hidden(self._frames(obs))
            features = self.encoder.project(hidden)
        self.live = live_fraction(hidden)  # learn() reads it with the update's figures
        with torch.no_grad():
            return features, self.encode(next_obs, self.encoder_target)

    def update_target(self) -> None:
        polyak_update(self.encoder_target, self.encoder, self.cfg.encoder_tau)
