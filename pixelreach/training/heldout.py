"""Generalisation, measured while training: every ``train.eval_every`` episodes the greedy policy
plays a fixed held-out set of target placements, and (``train.curriculum``) the range the
training targets are drawn from widens as it succeeds.

The held-out set spans the task's whole range, edges included, in its own env, so evaluation
never draws from the training env's generators: a run with evaluation trains exactly as one
without it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from pixelreach.env import PixelReachEnv
from pixelreach.training.episodes import play_greedy


@dataclass
class EvalRecord:
    """The evaluations so far (plain data, in the checkpoint)."""

    episodes: list[int] = field(default_factory=list)  # training episode of each evaluation
    reach_rates: list[float] = field(default_factory=list)  # on the full held-out set
    levels: list[float] = field(default_factory=list)  # curriculum level trained at
    # training wall seconds when each evaluation began (None: a run from before they were kept)
    wall_seconds: list[float | None] = field(default_factory=list)

    def first_at(self, rate: float) -> int | None:
        """The first training episode whose evaluation reached ``rate``."""
        hits = (e for e, r in zip(self.episodes, self.reach_rates, strict=True) if r >= rate)
        return next(hits, None)

    def summary(self) -> dict[str, Any]:
        return {
            "eval_reach_rate": self.reach_rates[-1] if self.reach_rates else None,
            "episodes_to_eval_90": self.first_at(0.9),
            "episodes_to_eval_95": self.first_at(0.95),
            "eval_history": [
                list(x) for x in zip(self.episodes, self.reach_rates, self.levels, strict=True)
            ],
            "eval_wall_seconds": list(self.wall_seconds),
        }


def reach_rate(env: PixelReachEnv, agent, placements: list[dict], seed: int) -> float:
    """Greedy episodes, one per placement, episode i reset with ``seed + i`` (what a placement
    leaves open, a randomized arm say, is the same at every evaluation): the fraction won."""
    played = (play_greedy(env, agent, seed=seed + i, options=p) for i, p in enumerate(placements))
    wins = [p.outcome == "win" for p in played]
    return sum(wins) / len(wins)


class HeldOut:
    """The held-out set and the curriculum of one run."""

    def __init__(self, env_kwargs: dict[str, Any], train_env: PixelReachEnv, cfg):
        self.cfg = cfg  # TrainConfig
        self.env = PixelReachEnv(**env_kwargs)
        self.train_env = train_env
        self.placements = self.env.evaluation_placements(cfg.eval_episodes, cfg.eval_seed)

    def due(self, episode: int) -> bool:
        return self.cfg.eval_every > 0 and episode % self.cfg.eval_every == 0

    def evaluate(
        self, agent, episode: int, record: EvalRecord, wall_seconds: float
    ) -> dict[str, float]:
        """Play the held-out set (``wall_seconds`` of training so far); with a curriculum, widen
        the training range when the policy reaches ``curriculum_threshold`` on placements of
        the range it trains on."""
        c, level = self.cfg, self.train_env.task.level
        rate = reach_rate(self.env, agent, self.placements, c.eval_seed)
        out = {"reach_rate": rate, "level": level}
        if c.curriculum and level < 1.0:
            here = self.env.evaluation_placements(c.eval_episodes, c.eval_seed, level)
            out["reach_rate_at_level"] = at_level = reach_rate(self.env, agent, here, c.eval_seed)
            if at_level >= c.curriculum_threshold:
                self.train_env.set_difficulty(min(1.0, level + c.curriculum_step))
        record.episodes.append(episode)
        record.reach_rates.append(rate)
        record.levels.append(level)
        record.wall_seconds.append(round(wall_seconds, 3))
        return out

    def close(self) -> None:
        self.env.close()
