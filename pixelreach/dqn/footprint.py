"""The DQN's footprint (budget.Footprint): what its replay, networks and update batches hold,
and what one update costs, from its config and the env's alone."""

from __future__ import annotations

from typing import Any

import numpy as np

from pixelreach.budget import Footprint, Part, forward_flops, on_meta
from pixelreach.dqn.config import DQNConfig
from pixelreach.dqn.network import QNetwork
from pixelreach.dqn.state_network import StateQNetwork
from pixelreach.rl.replay_size import replay_nbytes

FLOAT = 4  # bytes of a float32


def footprint(cfg: DQNConfig, env: Any) -> Footprint:
    if env.obs == "state":
        return _state_footprint(cfg, env)
    cam = env.camera
    channels = 3 * (1 if env.camera2 is None else 2)  # a second camera stacks 3 more
    n_actions = 2 * env.dof  # an estimate: each joint up or down
    stack = cfg.frame_stack
    in_shape = (channels * stack, cam.height, cam.width)
    # An update sees batch x seq_len frames with the LSTM, each a stack of frames otherwise.
    frames = cfg.batch_size * (cfg.seq_len if cfg.use_lstm else 1)

    net, params = on_meta(
        lambda: QNetwork(
            in_shape, n_actions, cfg.use_lstm, cfg.lstm_size, cfg.dueling, cfg.batch_norm
        )
    )
    # Q(s) with its backward (about twice the forward), then Q(s') for the target
    flops = frames * forward_flops(net, (cam.height, cam.width)) * (3 + 1)
    copies = _copies(cfg)
    pad = (cam.height + 2 * cfg.augment_shift) * (cam.width + 2 * cfg.augment_shift)
    # s and s' as uint8 (padded when shifted) and float32, and the activations, about as large
    batch_bytes = frames * channels * stack * (2 * pad + 2 * 2 * FLOAT * cam.height * cam.width)
    batch_key = ("agent.frame_stack", stack) if stack > 1 else ("agent.batch_size", cfg.batch_size)
    if cfg.augment_shift > 0:
        batch_key = ("agent.augment_shift", cfg.augment_shift)
    net_key = ("agent.frame_stack", stack)  # the first conv's inputs; else the frame's area
    if cfg.use_lstm:
        net_key = ("agent.lstm_size", cfg.lstm_size)
    elif stack == 1:
        net_key = ("env.camera.width", cam.width)
    # the replay as build.py makes it: uint8 frames, int64 actions, float32 rewards
    replay = replay_nbytes(cfg.replay_size, (cam.height, cam.width, channels), np.uint8)
    return Footprint(
        memory=[
            Part("agent.replay_size", cfg.replay_size, "replay", replay),
            Part(*batch_key, "update batches", batch_bytes),
            Part(*net_key, "networks", params * FLOAT * copies),
        ],
        flops=[_updates(cfg, batch_key, flops)],
        updates=[_updates(cfg, batch_key, 1)],  # one network's step each
    )


def _state_footprint(cfg: DQNConfig, env: Any) -> Footprint:
    """The state oracle's: float32 vectors in the replay, an MLP in place of the trunk."""
    dim, n_actions = env.state_size, 2 * env.dof
    net, params = on_meta(lambda: StateQNetwork(dim, n_actions, cfg.hidden_sizes, cfg.dueling))
    flops = cfg.batch_size * forward_flops(net) * (3 + 1)  # as above: Q(s), its backward, Q(s')
    copies = _copies(cfg)
    widths = ("agent.hidden_sizes", list(cfg.hidden_sizes))
    activations = cfg.batch_size * (2 * dim + 3 * sum(cfg.hidden_sizes)) * FLOAT
    return Footprint(
        memory=[
            Part(
                "agent.replay_size",
                cfg.replay_size,
                "replay",
                replay_nbytes(cfg.replay_size, (dim,), np.float32),
            ),
            Part("agent.batch_size", cfg.batch_size, "update batches", activations),
            Part(*widths, "networks", params * FLOAT * copies),
        ],
        flops=[_updates(cfg, widths, flops)],
        updates=[_updates(cfg, widths, 1)],
    )


def _copies(cfg: DQNConfig) -> int:
    """The network's copies held: weights, gradients, the optimizer's state (RMSprop one
    tensor, Adam two), a target copy."""
    return 2 + (2 if cfg.optimizer == "Adam" else 1) + (cfg.target_update > 0 or cfg.double_dqn)


def _updates(cfg: DQNConfig, key: tuple[str, Any], flops: float) -> Part:
    """One agent step's updates: ``flops`` each, agent.updates_per_step of them (the key named
    when there are several, else ``key``, what sizes one update)."""
    if cfg.updates_per_step > 1:
        key = ("agent.updates_per_step", cfg.updates_per_step)
    return Part(*key, "updates", flops * cfg.updates_per_step)
