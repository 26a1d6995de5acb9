"""The agent's networks, optimizer and replay, built from its config."""

from __future__ import annotations

import copy
from collections.abc import Callable

import numpy as np
import torch

from pixelreach.dqn.config import DQNConfig
from pixelreach.dqn.network import QNetwork
from pixelreach.dqn.per import PrioritizedReplay
from pixelreach.dqn.state_network import StateQNetwork
from pixelreach.rl.replay import ReplayMemory


def online_network(
    cfg: DQNConfig,
    obs_shape: tuple[int, ...],
    n_actions: int,
    seed: int,
    finish: Callable[[QNetwork], None] | None = None,
) -> QNetwork | StateQNetwork:
    """The online Q-network for (H, W, C) frames, or for (D,) states an MLP, its weights drawn
    from ``seed`` without touching the caller's global torch RNG. ``finish`` runs on the conv
    network inside the seeded block, so what it draws comes from the same seeded stream."""
    if len(obs_shape) == 1:
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            return StateQNetwork(obs_shape[0], n_actions, cfg.hidden_sizes, cfg.dueling)
    h, w, c = obs_shape
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        net = QNetwork(
            (c * cfg.frame_stack, h, w),
            n_actions,
            cfg.use_lstm,
            cfg.lstm_size,
            dueling=cfg.dueling,
            batch_norm=cfg.batch_norm,
        )
        if finish is not None:
            finish(net)
    return net


def optimizer(cfg: DQNConfig, net: torch.nn.Module) -> torch.optim.Optimizer:
    """The optimizer over the trainable weights (those with requires_grad), built after the
    whole network exists: the original built its head after the optimizer, so it never
    trained (agent=dqn_original's lazy_head brings that back)."""
    opt_cls = {"RMSprop": torch.optim.RMSprop, "Adam": torch.optim.Adam}[cfg.optimizer]
    trainable = [p for p in net.parameters() if p.requires_grad]
    # foreach: one fused call over all tensors instead of a Python loop (CPU default is off);
    # fused: one kernel per tensor group, the same update rounded differently.
    if cfg.fused_optimizer:
        return opt_cls(trainable, lr=cfg.lr, fused=True)
    return opt_cls(trainable, lr=cfg.lr, foreach=True)


def clip_gradients(cfg: DQNConfig, net: torch.nn.Module) -> None:
    """Clip ``net``'s gradients as cfg.grad_clip says: each element to ±grad_clip_value (the
    original's), their global norm to it, or not at all."""
    if cfg.grad_clip == "value":
        torch.nn.utils.clip_grad_value_(net.parameters(), cfg.grad_clip_value, foreach=True)
    elif cfg.grad_clip == "norm":
        torch.nn.utils.clip_grad_norm_(net.parameters(), cfg.grad_clip_value, foreach=True)


def frozen_copy(net: torch.nn.Module) -> torch.nn.Module:
    """A copy of ``net`` outside autograd: a target network, or the averaged evaluation one."""
    return copy.deepcopy(net).requires_grad_(False)


def replay(
    cfg: DQNConfig, shape: tuple[int, ...], dtype: np.dtype, rng: np.random.Generator
) -> ReplayMemory:
    """The replay of ``shape`` observations of ``dtype``: uniform, or prioritized."""
    if cfg.prioritized:
        return PrioritizedReplay(
            cfg.replay_size, shape, rng, cfg.per_alpha, cfg.per_eps, dtype=dtype
        )
    return ReplayMemory(cfg.replay_size, shape, rng, dtype=dtype)
