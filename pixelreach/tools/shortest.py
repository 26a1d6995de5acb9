"""The task's own difficulty, apart from any agent: the shortest win on each held-out placement.

    pixelreach-bench shortest [--random 20] [--out PATH] [-- train.py overrides]

Under position control the arm's joints sit on a lattice (each action moves one joint target by
±joint_delta), so the states reachable from the start pose are few enough to search them all.
A breadth-first search over them, with the env's own step (its contacts, limits and timeout),
finds for every placement of the run's held-out set the fewest actions that win, or that none
wins within max_steps. Beside it, the win rate of uniformly random actions says how often
ε-greedy exploration stumbles on a win. The observation plays no part, so the env is stepped
with state observations, which skip the render.
"""

from __future__ import annotations

import json
import statistics
from collections import deque
from typing import Any

import numpy as np

from pixelreach.env import PixelReachEnv
from pixelreach.training.config import Config, env_kwargs


def _key(env: PixelReachEnv) -> str:
    """What decides the rest of an episode: the joint targets (the angles follow them), any
    actions in flight, and the tube. Not the step count, so the first visit is the shortest.
    Rounded, because two paths to one pose sum their ±delta steps in different orders."""
    task = {k: v for k, v in env.task.get_state().items() if k != "reward"}
    return json.dumps(_rounded([env.actuator.get_state(), task]), sort_keys=True)


def _rounded(data):
    if isinstance(data, float):
        return round(data, 9)
    if isinstance(data, dict):
        return {k: _rounded(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [_rounded(v) for v in data]
    return data


def shortest_win(env: PixelReachEnv, seed: int, options: dict) -> tuple[list[int] | None, set]:
    """The fewest actions from reset(seed, options) to a win (None if none wins before the
    timeout), and the keys of the states the search visited."""
    env.reset(seed=seed, options=options)
    start = env.get_state()
    seen = {_key(env)}
    frontier = deque([(start, [])])
    while frontier:
        state, path = frontier.popleft()
        for action in range(env.action_space.n):
            env.set_state(state)
            *_, info = env.step(action)
            if info["outcome"] == "win":
                return [*path, action], seen
            if info["outcome"] is not None:  # lost or timed out: a dead end
                continue
            key = _key(env)
            if key not in seen:
                seen.add(key)
                frontier.append((env.get_state(), [*path, action]))
    return None, seen


def random_wins(env: PixelReachEnv, seed: int, options: dict, episodes: int) -> float:
    """Fraction of ``episodes`` of uniformly random actions that win."""
    rng = np.random.default_rng(seed)
    wins = 0
    for _ in range(episodes):
        env.reset(seed=seed, options=options)
        outcome = None
        while outcome is None:
            *_, info = env.step(int(rng.integers(env.action_space.n)))
            outcome = info["outcome"]
        wins += outcome == "win"
    return wins / episodes


def check(cfg: Config) -> str | None:
    """Why the search cannot run on this config (one line), or None."""
    if cfg.env.control != "position":
        return f"env.control={cfg.env.control} must be position: only its joints sit on a lattice"
    if cfg.env.sim_gap is not None or cfg.env.domain_randomization:
        return "env.sim_gap must be null: the search needs the clean, deterministic arm"
    return None


def search(cfg: Config, random_episodes: int = 20) -> dict[str, Any]:
    """Every held-out placement (train.eval_episodes from train.eval_seed, as training plays
    them): its shortest win and the random policy's win rate."""
    env = PixelReachEnv(**{**env_kwargs(cfg), "obs": "state"})
    try:
        t = cfg.train
        placements = env.evaluation_placements(t.eval_episodes, t.eval_seed)
        rows = []
        for i, options in enumerate(placements):
            seed = t.eval_seed + i  # the reset seed the held-out evaluation gives placement i
            path, seen = shortest_win(env, seed, options)
            row = {"placement": options, "shortest": None if path is None else len(path)}
            row |= {"actions": path, "states": len(seen)}
            if random_episodes:
                row["random_win_rate"] = random_wins(env, seed, options, random_episodes)
            rows.append(row)
    finally:
        env.close()
    steps = [r["shortest"] for r in rows if r["shortest"] is not None]
    summary = {
        "placements": len(rows),
        "winnable": len(steps) / len(rows),
        "shortest_median": statistics.median(steps) if steps else None,
        "shortest_range": [min(steps), max(steps)] if steps else None,
        "max_steps": cfg.env.max_steps,
    }
    if random_episodes:
        rates = [r["random_win_rate"] for r in rows]
        summary |= {"random_win_rate": statistics.fmean(rates), "random_episodes": random_episodes}
    return {"summary": summary, "placements": rows}


def print_search(report: dict) -> None:
    s = report["summary"]
    print(f"shortest wins on {s['placements']} held-out placements ({report['overrides']})")
    for r in report["placements"]:
        where = " ".join(f"{k}={v:.3g}" for k, v in r["placement"].items())
        random = f"  random {r['random_win_rate']:.2f}" if "random_win_rate" in r else ""
        print(f"  {where:<40} shortest {r['shortest']!s:>4}  states {r['states']:>6}{random}")
    line = f"  winnable {s['winnable']:.2f}"
    if s["shortest_median"] is not None:
        lo, hi = s["shortest_range"]
        line += f", shortest median {s['shortest_median']:g} ({lo}-{hi}) of {s['max_steps']} steps"
    if "random_win_rate" in s:
        line += f", random actions win {s['random_win_rate']:.3f}"
    print(line)
