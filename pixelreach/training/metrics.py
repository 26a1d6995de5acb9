"""Accuracy the way the report measured it, plus the original's cumulative printout."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np


def window_accuracy(wins: list[bool], window: int) -> float:
    """Wins over the last ``window`` episodes (fewer while fewer have run)."""
    recent = wins[-window:]
    return sum(recent) / len(recent) if recent else 0.0


def window_name(key: str, episodes: int) -> str:
    """A results figure's name as a log line should say it: accuracy_last100 over fewer than
    100 episodes is the accuracy over those, and is named for them (accuracy_last6)."""
    if key.endswith("_last100") and episodes < 100:
        return f"{key.removesuffix('_last100')}_last{episodes}"
    return key


def rolling_accuracy(wins: list[bool], window: int) -> np.ndarray:
    """Accuracy over the last ``window`` episodes after each episode (fewer at the start)."""
    w = np.asarray(wins, float)
    csum = np.concatenate([[0.0], np.cumsum(w)])
    n = np.arange(1, len(w) + 1)
    lo = np.maximum(0, n - window)
    return (csum[n] - csum[lo]) / (n - lo)


def episodes_to(wins: list[bool], threshold: float, window: int = 100) -> int | None:
    """First episode n >= window whose episodes n-window+1..n reach ``threshold`` accuracy."""
    if len(wins) < window:
        return None
    rolling = np.convolve(np.asarray(wins, float), np.ones(window), "valid") / window
    hits = np.flatnonzero(rolling >= threshold - 1e-12)
    return int(hits[0]) + window if hits.size else None


@dataclass
class Tally:
    """Per-episode outcomes of a training run and the figures derived from them."""

    outcomes: list[str] = field(default_factory=list)
    final_rewards: list[float] = field(default_factory=list)  # each episode's last reward
    win_reward: float | None = None  # REWARD_WIN: the original counted a win as a final
    # reward at or above it (None: no such count)

    @property
    def wins(self) -> list[bool]:
        return [o == "win" for o in self.outcomes]

    def add(self, outcome: str, final_reward: float = 0.0) -> None:
        self.outcomes.append(outcome)
        self.final_rewards.append(float(final_reward))

    def counts(self) -> Counter:
        return Counter(self.outcomes)

    def summary(self) -> dict[str, float | int | None]:
        wins = self.wins
        return {
            "accuracy_last100": window_accuracy(wins, 100),
            "accuracy_cumulative": window_accuracy(wins, len(wins)) if wins else 0.0,
            "accuracy_ma50": window_accuracy(wins, 50),
            "episodes_to_80": episodes_to(wins, 0.8),
            "episodes_to_90": episodes_to(wins, 0.9),
            "episodes_to_95": episodes_to(wins, 0.95),
            "accuracy_original": self.original_accuracy(),
        }

    def original_accuracy(self) -> float | None:
        """The original's printout: cumulative, a win being a final reward >= REWARD_WIN."""
        if self.win_reward is None or not self.final_rewards:
            return None
        return sum(r >= self.win_reward for r in self.final_rewards) / len(self.final_rewards)
