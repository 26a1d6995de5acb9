"""The DQN's evaluation net (agent.eval_ema): a moving average of the online weights that greedy
episodes act with and training never reads."""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch import nn

from pixelreach.rl import polyak_update


def follow(
    averaged: nn.Module, online: nn.Module, decay: float, frames: Callable[[], torch.Tensor]
) -> None:
    """Move ``averaged``'s weights toward ``online``'s by 1 - decay, and its BatchNorm running
    statistics by ``frames()`` (the update's) through its own trunk. Averaged weights give other
    activations than the online ones, which the online statistics would normalise wrongly:
    the greedy policy then swings far more than the online net's."""
    polyak_update(averaged, online, 1.0 - decay)
    if not any(isinstance(m, nn.BatchNorm2d) for m in averaged.modules()):
        return
    was_training = averaged.training
    averaged.train()  # train mode: BatchNorm folds this batch into its running statistics
    with torch.no_grad():
        averaged.trunk_statistics(frames())
    averaged.train(was_training)
