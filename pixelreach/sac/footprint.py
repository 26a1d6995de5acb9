"""The footprint (budget.Footprint) SAC and TD3 share: the replay of states (or of uint8 frames,
each stored once), twin critics with a target copy and an actor (and from pixels the encoder
and its target), and the updates of one agent step."""

from __future__ import annotations

from typing import Any

import numpy as np

from pixelreach.budget import Footprint, Part, forward_flops, on_meta
from pixelreach.rl.replay_size import replay_nbytes
from pixelreach.sac.actor_critic import TwinQ
from pixelreach.sac.config import OffPolicyConfig
from pixelreach.sac.encoder import PixelEncoder

FLOAT = 4  # bytes of a float32


def footprint(cfg: OffPolicyConfig, env: Any) -> Footprint:
    pixels = env.obs == "pixels"
    # the networks' input: the encoder's features, or the state (joint angles, velocities, the
    # target's xyz)
    obs_dim = cfg.feature_dim if pixels else env.state_size
    act_dim = env.dof
    batch = cfg.batch_size
    # the replay as OffPolicyAgent builds it: each observation once, rows by slot
    observation: tuple[int, ...] = (env.state_size,)
    encoder, encoder_flops, frames = 0, 0.0, 0
    if pixels:
        cam = env.camera
        observation = (cam.height, cam.width, 3 * (1 if env.camera2 is None else 2))  # uint8
        channels = 3 * (1 if env.camera2 is None else 2) * cfg.frame_stack
        net, encoder = on_meta(
            lambda: PixelEncoder((channels, cam.height, cam.width), cfg.feature_dim)
        )
        # s and s' as uint8 and float32, and the conv activations, about as large again
        frames = batch * 2 * channels * cam.width * cam.height * (1 + 2 * FLOAT)
        # s through the encoder and back (about 3 forwards), s' through its target
        encoder_flops = batch * forward_flops(net, (cam.height, cam.width)) * (3 + 1)

    _, critic = on_meta(lambda: TwinQ(obs_dim, act_dim, cfg.hidden_sizes))
    # An MLP's forward is one multiply-add per weight and sample; the critics' forward and
    # backward (about twice the forward), then the target critics' forward.
    flops = batch * 2 * critic * (3 + 1)
    # online and target critics, the actor (about half a twin); Adam's two moments, gradients
    params = critic * (2 + 4 + 1) + critic // 2 * (1 + 4) + encoder * (2 + 4)
    hidden = sum(cfg.hidden_sizes)
    delay = getattr(cfg, "policy_delay", 1)
    upd = ("agent.updates_per_step", cfg.updates_per_step)
    if cfg.updates_per_step == 1:
        upd = ("agent.batch_size", batch)
    return Footprint(
        memory=[
            Part(
                "agent.replay_size",
                cfg.replay_size,
                "replay",
                replay_nbytes(
                    cfg.replay_size,
                    observation,
                    np.uint8 if pixels else np.float32,
                    action_shape=(act_dim,),
                    action_dtype=np.float32,
                    reward_dtype=np.float64,
                    rows=True,
                    window=cfg.n_step,
                ),
            ),
            # activations of the critics and actor, kept for their backward passes
            Part(
                "agent.batch_size", batch, "update batches", batch * hidden * 3 * 3 * FLOAT + frames
            ),
            Part("agent.hidden_sizes", list(cfg.hidden_sizes), "networks", params * FLOAT),
        ],
        # the actor's update runs through the critics again: about twice the critics' update
        flops=[Part(*upd, "updates", (2 * flops + encoder_flops) * cfg.updates_per_step)],
        # the critics' step every update, the actor's every policy_delay (TD3's; SAC: each)
        updates=[Part(*upd, "network updates", (1 + 1 / delay) * cfg.updates_per_step)],
    )
