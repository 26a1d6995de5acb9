"""Why a run's loss or Q values became NaN or infinite, for the one line that stops it.

A lower lr is the advice only when the config shows no likelier cause: a non-finite reward,
unclipped gradients, raw 0-255 pixels, or rewards far larger than the report's."""

from __future__ import annotations

import math

from pixelreach.training.config import Config

LARGE_REWARD = 1000.0  # |reward| beyond which bootstrapped Q values grow past float32 quickly


def advice(cfg: Config, reward: float) -> str:
    if not math.isfinite(reward):
        return f"cause: the env returned a non-finite reward ({reward})"
    env, agent = cfg.env, cfg.agent
    causes = []
    if agent.grad_clip == "none":
        causes.append("gradients are not clipped (agent.grad_clip=none)")
    if not agent.scale_input:
        causes.append("the network sees 0-255 pixels (agent.scale_input=false)")
    if 2 * env.reward_k > LARGE_REWARD:
        causes.append(f"rewards reach ±{2 * env.reward_k:g} (env.reward_k={env.reward_k:g})")
    if env.reward_beta is not None and env.reward_beta > LARGE_REWARD:
        causes.append(f"the continuous reward is scaled by env.reward_beta={env.reward_beta:g}")
    if causes:
        return "likely cause: " + "; ".join(causes)
    return f"try a lower lr (lr={cfg.lr:g})"
