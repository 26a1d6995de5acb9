"""The averaged policy that greedy episodes act with (``agent.policy_average``, every agent):
Polyak-averaged copies of the networks acting reads, following the online ones by ``tau`` per
update. Training never reads the copies, so a run with an average trains exactly as one
without.

A learner's greedy policy, read at one update, can land anywhere in the motion that learning
keeps it in: held-out reach swung by up to 0.3 between evaluations 50 episodes apart on the
pixel presets. An average over the last ~1/tau updates evaluates where the policy has been
heading instead of where it stands. Every network acting reads is averaged at the same rate
(an actor and its encoder), so the averaged head reads features of the same age as those it
was trained on.

BatchNorm's running statistics are not weights: averaged weights give other activations than
the online ones, which the online statistics would normalise wrongly. A copy with BatchNorm
therefore refreshes its own statistics from each update's frames, through its own trunk.
"""

from __future__ import annotations

import copy
from collections.abc import Callable

import torch
from torch import nn

from pixelreach.rl import polyak_update


def has_batch_norm(module: nn.Module) -> bool:
    return any(isinstance(m, nn.modules.batchnorm._BatchNorm) for m in module.modules())


class PolicyAverage:
    """Averaged copies of ``online`` (name -> module), following them by ``tau`` per update;
    ``copies[name]`` is the averaged ``online[name]``."""

    def __init__(self, online: dict[str, nn.Module], tau: float) -> None:
        self.tau = float(tau)
        self.online = dict(online)
        self.copies = {
            name: copy.deepcopy(net).requires_grad_(False) for name, net in self.online.items()
        }

    def modules(self) -> dict[str, nn.Module]:
        """The copies as a checkpoint names them: ``<name>_average``."""
        return {f"{name}_average": net for name, net in self.copies.items()}

    def update(self, statistics: Callable[[nn.Module], None] | None = None) -> None:
        """One step toward the online weights; then ``statistics(copy)`` for each copy with
        BatchNorm, in train mode without gradient: the update's frames through the copy's
        trunk, which moves its running statistics and nothing else."""
        for name, net in self.copies.items():
            polyak_update(net, self.online[name], self.tau)
            if statistics is None or not has_batch_norm(net):
                continue
            was_training = net.training
            net.train()
            with torch.no_grad():
                statistics(net)
            net.train(was_training)
