"""RL arithmetic and storage that every agent shares: TD targets, Polyak averaging, the MLP and
the Adam they build, and the replay arrays as checkpoint data. Imports nothing of pixelreach."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import torch
from torch import nn


def td_target(
    reward: torch.Tensor,
    terminated: torch.Tensor,
    next_value: torch.Tensor,
    gamma: float | torch.Tensor,
) -> torch.Tensor:
    """r + γ·(1 − terminated)·V(s'): terminated transitions don't bootstrap, truncated do. γ a
    float, or one per transition (n-step rows: γ^k)."""
    return reward + gamma * (~terminated.bool()).to(reward.dtype) * next_value


def polyak_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """target <- (1 - tau) target + tau source, for every parameter."""
    with torch.no_grad():  # one foreach call instead of a Python loop over the tensors
        torch._foreach_lerp_(list(target.parameters()), list(source.parameters()), tau)


def mlp(in_dim: int, hidden: Sequence[int], out_dim: int) -> nn.Sequential:
    """Linear-ReLU layers of widths ``hidden``, then a linear output layer."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_dim, width), nn.ReLU()]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    return nn.Sequential(*layers)


def adam(params, lr: float) -> torch.optim.Adam:
    """Adam with the fused kernel (one call per step for all tensors) where torch has it."""
    try:
        return torch.optim.Adam(params, lr=lr, fused=True)
    except (RuntimeError, TypeError):  # an older torch without a fused Adam for this device
        return torch.optim.Adam(params, lr=lr, foreach=True)


def descend(optimizer: torch.optim.Optimizer, loss: torch.Tensor) -> None:
    """One optimizer step on ``loss``'s gradient in that optimizer's own parameters only (an
    actor's loss leaves the critic's gradients alone)."""
    optimizer.zero_grad(set_to_none=True)
    loss.backward(inputs=[p for group in optimizer.param_groups for p in group["params"]])
    optimizer.step()


def arrays_state(owner: Any, names: Iterable[str], used: int) -> dict[str, torch.Tensor]:
    """Copies of the first ``used`` rows of ``owner``'s numpy arrays ``names``, as CPU tensors:
    a replay's written rows as checkpoint data (an early checkpoint stays small)."""
    return {name: torch.from_numpy(getattr(owner, name)[:used].copy()) for name in names}


def load_arrays(
    owner: Any, names: Iterable[str], state: dict[str, Any], used: int, fill: dict | None = None
) -> None:
    """Write ``state``'s rows back into ``owner``'s arrays, and the rest of each array with its
    ``fill`` value (0 unless named): the inverse of arrays_state. Tensors or numpy arrays."""
    for name in names:
        array, rows = getattr(owner, name), state[name]
        array[used:] = (fill or {}).get(name, 0)
        np.copyto(array[:used], rows.cpu().numpy() if torch.is_tensor(rows) else rows)
