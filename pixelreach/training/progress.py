"""What a run has done so far: the counters, per-episode rows and the running episode, as the
checkpoint carries them (plain data, see checkpoint.py)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from pixelreach.training.heldout import EvalRecord
from pixelreach.training.metrics import Tally

HISTORY_KEYS = ("return", "length", "exploration", "final_distance", "max_tip_speed")
LEARN_KEYS = ("loss", "q_mean")  # every agent's learn() returns these; others go to extras


@dataclass
class Episode:
    """Running figures of the episode in progress."""

    ret: float = 0.0
    length: int = 0
    losses: list[float] = field(default_factory=list)
    qs: list[float] = field(default_factory=list)
    max_tip_speed: float = 0.0
    extras: dict[str, list[float]] = field(default_factory=dict)  # actor_loss, alpha, entropy

    def add(self, reward: float, info: dict, update: dict | None) -> None:
        self.ret += reward
        self.length += 1
        self.max_tip_speed = max(self.max_tip_speed, info["tip_speed"])
        if update is not None:
            self.losses.append(update["loss"])
            self.qs.append(update["q_mean"])
            for key, value in update.items():
                if key not in LEARN_KEYS:
                    self.extras.setdefault(key, []).append(value)

    def stats(self, info: dict, exploration: float) -> dict:
        return {
            "return": self.ret,
            "length": self.length,
            "exploration": exploration,
            "final_distance": info["distance"],
            "max_tip_speed": self.max_tip_speed,
            "loss": float(np.mean(self.losses)) if self.losses else None,
            "q_mean": float(np.mean(self.qs)) if self.qs else None,
            "extras": {k: float(np.mean(v)) for k, v in self.extras.items() if v},
        }


@dataclass
class Progress:
    """Counters that a checkpoint carries besides the agent and the env."""

    episode: int = 0  # finished episodes
    steps: int = 0  # agent steps
    wall_seconds: float = 0.0  # training time before this process
    in_episode: bool = False
    current: Episode = field(default_factory=Episode)
    tally: Tally = field(default_factory=Tally)
    history: list[dict] = field(default_factory=list)  # one row per finished episode
    evals: EvalRecord = field(default_factory=EvalRecord)  # held-out evaluations

    def end_episode(self, info: dict, reward: float, exploration: float) -> dict:
        """Close the running episode that ended with ``reward``; returns its figures
        (exploration: the agent's epsilon, alpha or noise std)."""
        self.in_episode = False
        self.episode += 1
        self.tally.add(info["outcome"], reward)
        stats = self.current.stats(info, exploration)
        row = {k: stats[k] for k in HISTORY_KEYS}
        self.history.append({"episode": self.episode, "outcome": info["outcome"], **row})
        return stats

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, saved: dict[str, Any]) -> Progress:
        evals = saved["evals"]
        if "wall_seconds" not in evals:  # a checkpoint from before evaluations kept their time
            evals = {**evals, "wall_seconds": [None] * len(evals["episodes"])}
        return cls(
            **{k: v for k, v in saved.items() if k not in ("current", "tally", "evals")},
            current=Episode(**saved["current"]),
            tally=Tally(**saved["tally"]),
            evals=EvalRecord(**evals),
        )
