"""One greedy episode (no exploration, nothing stored or learned), the unit of every evaluation:
training's end-of-run videos and evaluate.py both play their episodes with this (evaluate.py
with epsilon=... mixes in random actions)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class Played:
    """What a greedy episode did, and what was seen if asked for."""

    outcome: str
    final_distance: float  # metres
    max_tip_speed: float  # m/s
    length: int  # agent steps
    ret: float  # undiscounted return
    frames: list[np.ndarray] = field(default_factory=list)  # the agent's observations
    views: list[np.ndarray] = field(default_factory=list)  # env.render() images
    trace: list[dict] = field(default_factory=list)  # the kept info keys, reset and every step

    def figures(self) -> dict[str, Any]:
        return {
            "outcome": self.outcome,
            "final_distance": self.final_distance,
            "max_tip_speed": self.max_tip_speed,
            "length": self.length,
            "return": self.ret,
        }


def play_greedy(
    env,
    agent,
    seed: int | None = None,
    options: dict | None = None,
    frames: bool = False,
    views: bool = False,
    realtime: float = 0.0,
    trace: tuple[str, ...] = (),
    epsilon: float = 0.0,
) -> Played:
    """Reset ``env`` (with ``seed``/``options``) and run ``agent``'s greedy policy to the end.

    ``frames`` keeps the observations, ``views`` the env's render() images, ``trace`` those info
    keys (the ones present) after the reset and each step; ``realtime`` sleeps that many seconds
    per step (the pybullet GUI at real speed). With ``epsilon`` > 0 (discrete actions), each
    step takes a uniformly random action with that probability, drawn from ``seed``: the agent
    still acts on every frame, so its frame stack and LSTM state advance as in training."""
    obs, info = env.reset(seed=seed, options=options)
    agent.begin_greedy_episode()
    seen = [obs] if frames else []
    shown = [env.render()] if views else []
    kept = [{k: info[k] for k in trace if k in info}] if trace else []
    ret, top_speed, done = 0.0, 0.0, False
    # a stream apart from the env's own, which the same seed starts
    nudge = np.random.default_rng(None if seed is None else [seed, 1]) if epsilon else None
    while not done:
        action = agent.act(obs, greedy=True)
        if nudge is not None and nudge.random() < epsilon:
            action = int(nudge.integers(env.action_space.n))
        obs, reward, terminated, truncated, info = env.step(action)
        ret += reward
        top_speed = max(top_speed, info["tip_speed"])
        done = terminated or truncated
        if frames:
            seen.append(obs)
        if views:
            shown.append(env.render())
        if trace:
            kept.append({k: info[k] for k in trace if k in info})
        if realtime:
            time.sleep(realtime)
    return Played(
        info["outcome"], info["distance"], top_speed, info["step"], ret, seen, shown, kept
    )
