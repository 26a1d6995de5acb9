"""The pixel agents' encoder, as in DrQ: the conv trunk every pixel agent uses (without
BatchNorm; its activation a choice), then a linear projection to ``feature_dim`` features,
LayerNorm and tanh.

Only the critic's loss trains it: the actor reads its features detached, so the policy's
gradient never reshapes what the critic sees. A target copy encodes s' for the target critic
and follows the online encoder by Polyak averaging.
"""

from __future__ import annotations

import torch
from torch import nn

from pixelreach.rl.frames import conv_trunk, trunk_features


class PixelEncoder(nn.Module):
    """float (N, C, H, W) frames in [0, 1] -> (N, feature_dim) features in (-1, 1)."""

    def __init__(
        self, in_shape: tuple[int, int, int], feature_dim: int, activation: str = "relu"
    ) -> None:
        super().__init__()
        self.in_shape = tuple(int(d) for d in in_shape)
        self.trunk = conv_trunk(self.in_shape[0], batch_norm=False, activation=activation)
        n = trunk_features(self.trunk, self.in_shape)
        # LayerNorm then tanh bound the features, so the critics' inputs keep one scale while
        # the convolutions learn.
        self.project = nn.Sequential(
            nn.Linear(n, feature_dim), nn.LayerNorm(feature_dim), nn.Tanh()
        )

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        return self.project(self.hidden(frames))

    def hidden(self, frames: torch.Tensor) -> torch.Tensor:
        """The trunk's flat output (N, 800 at 64 x 64), before the projection."""
        # channels_last: the layout the conv kernels are fastest in on the CPU (the DQN's too)
        return self.trunk(frames.contiguous(memory_format=torch.channels_last))
