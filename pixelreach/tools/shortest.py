"""The task's own difficulty, apart from any agent: the shortest win on each held-out placement.

    pixelreach-bench shortest [--random 20] [--runs RUN ...] [--out PATH] [-- train.py overrides]

Under position control the arm's joints sit on a lattice (each action moves one joint target by
±joint_delta), so the states reachable from the start pose are few enough to search them all.
A breadth-first search over them, with the env's own step (its contacts, limits and timeout),
finds for every placement of the run's held-out set the fewest actions that win, or that none
wins within max_steps. Beside it, the win rate of uniformly random actions says how often
ε-greedy exploration stumbles on a win. The observation plays no part, so the env is stepped
with state observations, which skip the render.

``--runs`` sets trained agents beside it: each run's greedy episodes on the same held-out set,
as ``evaluate.py checkpoint=<run> placements=heldout`` wrote them, counted per placement and
grouped by each placement coordinate and by the shortest win, to show where the agents miss.
"""

from __future__ import annotations

import json
import statistics
from collections import defaultdict, deque
from pathlib import Path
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


def heldout_episodes(run: str) -> list[dict]:
    """A run's greedy held-out episodes, as evaluate.py wrote them; ValueError (one line)."""
    path = Path(run) / "eval_clean_heldout.json"
    if not path.is_file():
        raise ValueError(
            f"--runs {run}: no {path.name}; run evaluate.py checkpoint={run} placements=heldout"
        )
    episodes = json.loads(path.read_text()).get("per_episode")
    if not isinstance(episodes, list):
        raise ValueError(f"--runs {run}: {path.name} has no per-episode list; evaluate it again")
    return episodes


def search(cfg: Config, random_episodes: int = 20, runs: dict | None = None) -> dict[str, Any]:
    """Every held-out placement (train.eval_episodes from train.eval_seed, as training plays
    them): its shortest win, the random policy's win rate and, for ``runs`` (run: its
    heldout_episodes), the trained agents'."""
    env = PixelReachEnv(**{**env_kwargs(cfg), "obs": "state"})
    try:
        t = cfg.train
        placements = env.evaluation_placements(t.eval_episodes, t.eval_seed)
        for run, episodes in (runs or {}).items():  # before the search, not after its minutes
            if [_name(e["placement"]) for e in episodes] != list(map(_name, placements)):
                raise ValueError(f"--runs {run}: its held-out placements are not this config's")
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
    if runs:
        summary |= agents_on(rows, runs)
    return {"summary": summary, "placements": rows}


def _name(placement: dict) -> str:
    return json.dumps(placement, sort_keys=True)


def _numeric(item: tuple) -> tuple:
    value = item[0]
    return (value is None, 0 if value is None else value)  # an unwinnable row goes last


def agents_on(rows: list[dict], runs: dict[str, list[dict]]) -> dict[str, Any]:
    """Each row's wins by the runs' agents (in place), and their win rate overall and grouped
    by each placement coordinate and by the shortest win."""
    for i, r in enumerate(rows):  # a run's episode i played placement i (search checked)
        r["agent_wins"] = sum(episodes[i]["outcome"] == "win" for episodes in runs.values())
    groups: dict[str, dict] = defaultdict(lambda: defaultdict(list))
    for r in rows:
        for key, value in [*r["placement"].items(), ("shortest", r["shortest"])]:
            groups[key][round(value, 6) if isinstance(value, float) else value].append(r)
    n = len(runs)

    def rate(rs: list[dict]) -> float:
        return sum(r["agent_wins"] for r in rs) / (n * len(rs))

    return {
        "agent_runs": list(runs),
        "agent_win_rate": rate(rows),
        "agent_win_rate_by": {
            key: {str(v): rate(rs) for v, rs in sorted(by.items(), key=_numeric)}
            for key, by in groups.items()
        },
    }


def print_search(report: dict) -> None:
    s = report["summary"]
    print(f"shortest wins on {s['placements']} held-out placements ({report['overrides']})")
    for r in report["placements"]:
        where = " ".join(f"{k}={v:.3g}" for k, v in r["placement"].items())
        random = f"  random {r['random_win_rate']:.2f}" if "random_win_rate" in r else ""
        agents = f"  agents {r['agent_wins']}/{len(s['agent_runs'])}" if "agent_wins" in r else ""
        print(
            f"  {where:<40} shortest {r['shortest']!s:>4}  states {r['states']:>6}{random}{agents}"
        )
    line = f"  winnable {s['winnable']:.2f}"
    if s["shortest_median"] is not None:
        lo, hi = s["shortest_range"]
        line += f", shortest median {s['shortest_median']:g} ({lo}-{hi}) of {s['max_steps']} steps"
    if "random_win_rate" in s:
        line += f", random actions win {s['random_win_rate']:.3f}"
    print(line)
    if "agent_runs" in s:
        print(f"  {len(s['agent_runs'])} agents win {s['agent_win_rate']:.2f}; by")
        for key, by in s["agent_win_rate_by"].items():
            print(f"    {key}: " + ", ".join(f"{v} {rate:.2f}" for v, rate in by.items()))


def add_parser(sub) -> None:
    from pixelreach.tools import args as a

    p = sub.add_parser("shortest", help="fewest actions to win each held-out placement")
    p.add_argument(
        "--random",
        type=a.count(1_000_000, low=0),
        default=20,
        help="random-action episodes per placement (default 20)",
    )
    p.add_argument(
        "--runs", nargs="+", default=[], help="trained runs to set beside it (evaluated heldout)"
    )
    p.add_argument("--out", default="outputs/bench/shortest.json", help="JSON file to write")
    p.add_argument("overrides", nargs="*", help="train.py overrides, after --")
    p.set_defaults(func=cmd_shortest)


def cmd_shortest(args) -> int:
    from pixelreach.cli.checks import Refused, config_of, refuse
    from pixelreach.tools.bench_env import machine_info, now
    from pixelreach.training.files import write_json

    try:
        cfg = config_of(args.overrides)
    except Refused as err:
        refuse(err)
    if (why := check(cfg)) is not None:
        refuse(Refused(f"bad config: {why}"))
    try:
        runs = {run: heldout_episodes(run) for run in args.runs}
        report = search(cfg, args.random, runs)
    except ValueError as err:
        refuse(Refused(str(err)))
    report = {"benchmark": "shortest", "when": now(), "overrides": args.overrides, **report}
    print_search(report)
    print(f"  wrote {write_json({**report, 'machine': machine_info()}, args.out)}")
    return 0
