"""Our SAC beside Stable-Baselines3's, on the same env, seeds, step budget and settings.

    pixelreach-bench sac [--seeds 0 1 2] [--episodes 300] [--out outputs/bench/sac.json]
                         [-- train.py overrides, e.g. agent.batch_size=256]

Ours runs through the training loop with ``+experiment=reach_sac`` (and the overrides) for
``--episodes`` episodes; SB3's ``SAC`` then trains on an env built from the same config for the
same number of agent steps, with the same batch, network widths, update rate, learning rate,
gamma, tau, replay size, random-action phase and entropy tuning, through its public API. Each
side: training steps/s (env and learning, wall clock, 1 torch thread), steps per CPU second of
the process (what a shared machine's wall clock blurs), the reach rate of the last 100 training
episodes finished within the budget, and the held-out reach rate: the final policy, greedy, on
the same 100 goals (train.eval_seed's set) for both sides. The last 100 training episodes of the
side that reaches sooner span fewer steps, closer to the end of the budget; the held-out set
compares the two policies at exactly equal steps. Runs alternate ours/SB3 per seed so a change
in the machine's load hits both. Needs ``pip install -e .[sb3]``.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import gymnasium as gym

from pixelreach.tools.peers import GreedySB3, Outcomes, sb3_settings
from pixelreach.training.config import Config, env_kwargs

WINDOW = 100  # episodes in the reach rate
EVAL_EPISODES = 100  # held-out goals each final policy plays greedily
TARGET_SPEEDUP = 2.0  # ours over SB3 in training steps/s


def reach_rate(outcomes: list[str]) -> float | None:
    last = outcomes[-WINDOW:]
    return sum(o == "win" for o in last) / len(last) if last else None


def compose(overrides: list[str]) -> Config:
    """reach_sac's config with ``overrides``, validated (checks.Refused: one line)."""
    from pixelreach.cli.checks import config_of

    return config_of(["+experiment=reach_sac", *overrides])


def run_ours(cfg: Config, out: Path) -> dict:
    from pixelreach.training.loop import train

    cpu = time.process_time()
    results = train(cfg, out)
    cpu = time.process_time() - cpu
    outcomes = [row["outcome"] for row in _rows(out)]
    return {
        "steps": results["steps"],
        "episodes": results["episodes"],
        "wall_seconds": results["wall_seconds"],
        "steps_per_second": results["steps"] / results["wall_seconds"],
        "cpu_seconds": cpu,
        "steps_per_cpu_second": results["steps"] / cpu,
        "reach_rate_last100": reach_rate(outcomes),
        "eval_reach_rate": heldout(cfg, lambda env: trained_agent(cfg, env, out)),
    }


def trained_agent(cfg: Config, env: gym.Env, run_dir: Path):
    from pixelreach.training import agents, checkpoint

    bundle = checkpoint.load(run_dir / checkpoint.FILENAME)
    return agents.restore(bundle, cfg.agent, env, "cpu", cfg.seed)


def heldout(cfg: Config, policy_for) -> float:
    """The held-out reach rate of ``policy_for(env)``: greedy, on EVAL_EPISODES goals of
    train.eval_seed's set, each episode reset as the training loop's evaluation resets it."""
    from pixelreach.env import PixelReachEnv
    from pixelreach.training.heldout import reach_rate as heldout_reach_rate

    seed = cfg.train.eval_seed
    with PixelReachEnv(**env_kwargs(cfg)) as env:
        placements = env.evaluation_placements(EVAL_EPISODES, seed)
        return heldout_reach_rate(env, policy_for(env), placements, seed)


def _rows(run_dir: Path) -> list[dict]:
    import csv

    with open(run_dir / "episodes.csv") as f:
        return list(csv.DictReader(f))


def run_sb3(cfg: Config, steps: int) -> dict:
    import torch
    from stable_baselines3 import SAC

    from pixelreach.env import PixelReachEnv

    torch.set_num_threads(1)
    a = cfg.agent
    env = Outcomes(PixelReachEnv(**env_kwargs(cfg)))
    model = SAC("MlpPolicy", env, **sb3_settings(a), seed=cfg.seed)
    t0, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=steps, progress_bar=False)
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu
    env.close()
    return {
        "steps": steps,
        "episodes": len(env.outcomes),
        "wall_seconds": wall,
        "steps_per_second": steps / wall,
        "cpu_seconds": cpu,
        "steps_per_cpu_second": steps / cpu,
        "reach_rate_last100": reach_rate(env.outcomes),
        "eval_reach_rate": heldout(cfg, lambda env: GreedySB3(model)),
    }


def bench_sac(
    seeds: list[int], episodes: int, base: Config, overrides: list[str], out: Path
) -> dict:
    """Both sides on each seed, from ``base`` (``compose(overrides)``)."""
    runs = []
    started = time.perf_counter()
    for seed in seeds:
        train_cfg = replace(
            base.train,
            episodes=episodes,
            checkpoint_every=episodes,
            video_episodes=0,
            progress=False,
            torch_threads=1,
        )
        cfg = replace(base, seed=seed, train=train_cfg)
        with tempfile.TemporaryDirectory(dir=out.parent if out.parent.exists() else None) as tmp:
            ours = run_ours(cfg, Path(tmp))
        sb3 = run_sb3(cfg, ours["steps"])
        runs.append({"seed": seed, "ours": ours, "sb3": sb3})
        print(
            f"  seed {seed}: ours {ours['steps_per_second']:.0f} steps/s reach "
            f"{ours['reach_rate_last100']} held-out {ours['eval_reach_rate']}, SB3 "
            f"{sb3['steps_per_second']:.0f} steps/s reach {sb3['reach_rate_last100']} held-out "
            f"{sb3['eval_reach_rate']} ({ours['steps']} steps)",
            flush=True,
        )

    def median(side: str, key: str):
        values = [r[side][key] for r in runs if r[side][key] is not None]
        return statistics.median(values) if values else None

    summary = {
        side: {
            k: median(side, k)
            for k in (
                "steps_per_second",
                "steps_per_cpu_second",
                "reach_rate_last100",
                "eval_reach_rate",
            )
        }
        for side in ("ours", "sb3")
    }
    speedups = [r["ours"]["steps_per_second"] / r["sb3"]["steps_per_second"] for r in runs]
    summary["speedup_median"] = statistics.median(speedups)
    summary["speedups"] = speedups
    # CPU seconds of this process: on a shared machine the wall clock also measures the others.
    cpu_speedups = [
        r["ours"]["steps_per_cpu_second"] / r["sb3"]["steps_per_cpu_second"] for r in runs
    ]
    summary["cpu_speedup_median"] = statistics.median(cpu_speedups)

    def at_least(key: str) -> bool | None:
        ours, sb3 = summary["ours"][key], summary["sb3"][key]
        return None if None in (ours, sb3) else ours >= sb3

    summary["pass"] = {
        f"speedup >= {TARGET_SPEEDUP}": summary["speedup_median"] >= TARGET_SPEEDUP,
        "reach rate last 100 >= SB3's": at_least("reach_rate_last100"),
        "held-out reach rate >= SB3's": at_least("eval_reach_rate"),
    }
    a = base.agent
    return {
        "benchmark": "sac",
        "settings": {
            "overrides": ["+experiment=reach_sac", *overrides],
            "episodes_ours": episodes,
            "seeds": seeds,
            "batch_size": a.batch_size,
            "hidden_sizes": list(a.hidden_sizes),
            "updates_per_step": a.updates_per_step,
            "learning_starts": a.learning_starts,
            "lr": a.lr,
            "gamma": a.gamma,
            "tau": a.tau,
            "torch_threads": 1,
            "env": env_kwargs(base) | {"sim_gap": str(base.env.sim_gap)},
        },
        "total_wall_seconds": round(time.perf_counter() - started, 1),
        "summary": summary,
        "runs": runs,
    }


# The columns of docs/data/sac-sb3.json (``pixelreach-bench sac --table``), a rows table.
DOCS_COLUMNS = [
    "seed",
    {"title": "steps (both)", "format": "{:,}"},
    {"title": "pixelreach steps/s", "format": "{:.0f}"},
    {"title": "SB3 steps/s", "format": "{:.0f}"},
    {"title": "speedup, wall", "format": "{:.2f}×"},
    {"title": "per CPU second", "format": "{:.2f}×"},
    {"title": "held-out reach: ours / SB3", "format": "{:.2f} / {:.2f}"},
    {"title": "reach, last 100: ours / SB3", "format": "{:.2f} / {:.2f}"},
    "SB3's episodes in those steps",
]


def docs_table(report: dict, table: str = "PATH") -> dict:
    """One row per seed and a row of medians, as docs/lesson.md shows them."""
    from pixelreach.tools.table_data import rows_table

    rows = []
    for r in report["runs"]:
        ours, sb3 = r["ours"], r["sb3"]
        rows.append(
            [
                str(r["seed"]),
                ours["steps"],
                ours["steps_per_second"],
                sb3["steps_per_second"],
                ours["steps_per_second"] / sb3["steps_per_second"],
                ours["steps_per_cpu_second"] / sb3["steps_per_cpu_second"],
                [ours["eval_reach_rate"], sb3["eval_reach_rate"]],
                [ours["reach_rate_last100"], sb3["reach_rate_last100"]],
                sb3["episodes"],
            ]
        )
    s = report["summary"]
    ours, sb3 = s["ours"], s["sb3"]
    medians = [
        f"{ours['steps_per_second']:.0f}",
        f"{sb3['steps_per_second']:.0f}",
        f"{s['speedup_median']:.2f}×",
        f"{s['cpu_speedup_median']:.2f}×",
        f"{ours['eval_reach_rate']:.2f} / {sb3['eval_reach_rate']:.2f}",
        f"{ours['reach_rate_last100']:.2f} / {sb3['reach_rate_last100']:.2f}",
    ]
    rows.append(["**median**", "", *(f"**{m}**" for m in medians), ""])
    settings, machine = report["settings"], report.get("machine", {})
    return rows_table(
        DOCS_COLUMNS,
        rows,
        source=f"pixelreach-bench sac --seeds {' '.join(map(str, settings['seeds']))} "
        f"--episodes {settings['episodes_ours']} --table {table} "
        f"({' '.join(settings['overrides'])})",
        machine=machine.get("cpu") or machine.get("processor", "not recorded"),
        when=report.get("when", "not recorded"),
    )


def print_sac(report: dict) -> None:
    s = report["summary"]
    print(
        f"SAC side by side ({report['total_wall_seconds']} s, seeds {report['settings']['seeds']})"
    )
    for side, name in (("ours", "pixelreach"), ("sb3", "Stable-Baselines3")):
        r = s[side]
        print(
            f"  {name:<18} {r['steps_per_second']:.0f} steps/s (median), "
            f"{r['steps_per_cpu_second']:.0f} steps per CPU s, reach rate last 100 "
            f"{r['reach_rate_last100']}, held-out {r['eval_reach_rate']}"
        )
    print(
        f"  speedup {s['speedup_median']:.2f}x wall, {s['cpu_speedup_median']:.2f}x CPU "
        f"(target >= {TARGET_SPEEDUP}x); {s['pass']}"
    )
