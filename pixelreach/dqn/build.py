"""The agent's network and optimizer, built from its config (quirks included)."""

from __future__ import annotations

import torch

from pixelreach.dqn.config import AgentConfig
from pixelreach.dqn.network import QNetwork
from pixelreach.dqn.quirks import init_like_torch_0_3


def online_network(
    cfg: AgentConfig, obs_shape: tuple[int, int, int], n_actions: int, seed: int
) -> QNetwork:
    """The online Q-network for (H, W, C) frames, its weights drawn from ``seed`` without
    touching the caller's global torch RNG."""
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
        if cfg.lazy_head:  # frozen: outside the optimizer, no gradient to keep
            for lazy in (net.head, net.lstm):
                if lazy is not None:
                    init_like_torch_0_3(lazy)
                    lazy.requires_grad_(False)
    # Train-mode BatchNorm needs more than one value per channel; at batch 1 that is the last
    # conv map's area.
    if cfg.bn_train_acting and net.feature_size <= net.trunk.conv3.out_channels:
        raise ValueError(
            f"AgentConfig.bn_train_acting needs a last conv map larger than 1x1 (frames of at "
            f"least 37x37), got {h}x{w} frames"
        )
    return net


def optimizer(cfg: AgentConfig, net: QNetwork) -> torch.optim.Optimizer:
    """The optimizer over the trainable weights, built after the whole network exists: the
    original built its head lazily, in the first forward(), after the optimizer, so the head
    never trained (lazy_head brings that back)."""
    opt_cls = {"RMSprop": torch.optim.RMSprop, "Adam": torch.optim.Adam}[cfg.optimizer]
    trainable = [p for p in net.parameters() if p.requires_grad]
    # foreach: one fused call over all tensors instead of a Python loop (CPU default is off);
    # fused: one kernel per tensor group, the same update rounded differently.
    if cfg.fused_optimizer:
        return opt_cls(trainable, lr=cfg.lr, fused=True)
    return opt_cls(trainable, lr=cfg.lr, foreach=True)
