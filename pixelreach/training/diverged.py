"""Why a run's loss or Q values became NaN or infinite, for the one line that stops it.

A lower lr is the advice only when the config shows no likelier cause: a non-finite reward,
the agent's own (its divergence_causes: unclipped gradients, raw pixels, ...), or rewards far
larger than the report's. The advice names the agent's own knobs (its divergence_knobs)."""

from __future__ import annotations

import math

from pixelreach.training import agents
from pixelreach.training.config import Config

LARGE_REWARD = 1000.0  # |reward| beyond which bootstrapped Q values grow past float32 quickly


def advice(cfg: Config, reward: float) -> str:
    if not math.isfinite(reward):
        return f"cause: the env returned a non-finite reward ({reward})"
    env, cls = cfg.env, agents.agent_class(cfg.agent)
    causes = cls.divergence_causes(cfg.agent, env)
    if 2 * env.reward_k > LARGE_REWARD:
        causes.append(f"rewards reach ±{2 * env.reward_k:g} (env.reward_k={env.reward_k:g})")
    if env.reward_beta is not None and env.reward_beta > LARGE_REWARD:
        causes.append(f"the continuous reward is scaled by env.reward_beta={env.reward_beta:g}")
    if causes:
        return "likely cause: " + "; ".join(causes)
    values = [f"{k}={_value(cfg, k)}" for k in cls.divergence_knobs]
    return f"try a lower lr, or another of agent={cls.name}'s knobs ({', '.join(values)})"


def _value(cfg: Config, dotted: str):
    node = cfg
    for part in dotted.split("."):
        node = getattr(node, part)
    return f"{node:g}" if isinstance(node, float) else node
