"""The footprint (budget.Footprint) SAC and TD3 share: the replay of state transitions, twin
critics with a target copy and an actor, and the updates of one agent step."""

from __future__ import annotations

from typing import Any

from pixelreach.budget import Footprint, Part, on_meta
from pixelreach.sac.config import OffPolicyConfig
from pixelreach.sac.networks import TwinQ

FLOAT = 4  # bytes of a float32


def footprint(cfg: OffPolicyConfig, env: Any) -> Footprint:
    obs_dim = env.state_size  # joint angles, joint velocities, the target's xyz (the state)
    act_dim = env.dof
    batch = cfg.batch_size

    _, critic = on_meta(lambda: TwinQ(obs_dim, act_dim, cfg.hidden_sizes))
    # An MLP's forward is one multiply-add per weight and sample; the critics' forward and
    # backward (about twice the forward), then the target critics' forward.
    flops = batch * 2 * critic * (3 + 1)
    # online and target critics, the actor (about half a twin); Adam's two moments, gradients
    params = critic * (2 + 4 + 1) + critic // 2 * (1 + 4)
    hidden = sum(cfg.hidden_sizes)
    upd = ("agent.updates_per_step", cfg.updates_per_step)
    if cfg.updates_per_step == 1:
        upd = ("agent.batch_size", batch)
    return Footprint(
        memory=[
            Part(
                "agent.replay_size",
                cfg.replay_size,
                "replay",
                cfg.replay_size * (2 * obs_dim + act_dim + 2) * FLOAT,
            ),
            # activations of the critics and actor, kept for their backward passes
            Part("agent.batch_size", batch, "update batches", batch * hidden * 3 * 3 * FLOAT),
            Part("agent.hidden_sizes", list(cfg.hidden_sizes), "networks", params * FLOAT),
        ],
        # the actor's update runs through the critics again: about twice the critics' update
        flops=[Part(*upd, "updates", 2 * flops * cfg.updates_per_step)],
    )
