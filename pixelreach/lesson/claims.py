"""The course page's predictions about reward design, measured with SAC on the point-reach task.

    python -m pixelreach.lesson claims [--seeds 5] [--episodes 300] [--jobs 2]
                                       [--eval-episodes 10] [--out outputs/claims] [--reuse]
                                       [-- overrides]

Trains ``+experiment=reach_sac`` (the point task) through train.py for each of five reward modes
(sparse, shaped, misshaped, potential, and shaped plus the energy penalty) x seeds, ``--jobs`` runs
at a time with one torch thread each. After each run its policy plays ``--eval-episodes`` greedy
episodes with ``env.reach_ends_episode=false``, so what the tip does after reaching shows.

Per run it records the training reach rate over episodes, the final distance and max tip speed
(training, last 100 episodes, and greedy), the overshoot and the joint-limit hits (greedy), and
writes claims.md / claims.csv / claims.json and two figures into ``--out``:
reach_rate.png (reach rate over episodes per mode, mean and min-max over seeds) and distance.png
(the tip's distance to the goal over time in greedy episodes of each mode's median seed). Each
of the page's five claims then gets a verdict with its numbers.

Overshoot (metres), per greedy episode: t* is the first step with distance <= goal_tolerance, or
the step of closest approach if the tip never gets that close; overshoot = the max distance at or
after t* minus the episode's closest distance. A tip that stops on the goal scores ~0 (its
wobble inside the tolerance); one that flies through scores how far past it went.
Joint-limit hits: info["joint_limit_hits"] summed over the episode's steps (a per-step count, as
the point task reports it).

This module runs; claims_report.py turns the runs into the table, verdicts and figures.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from pixelreach.lesson.claims_report import report

TRACE = ("distance", "tip_speed", "joint_limit_hits")


def modes(action_penalty: float) -> dict[str, list[str]]:
    """The compared reward modes and their overrides (action_penalty: weight per step)."""
    off = "env.action_penalty=0"
    return {
        "sparse": ["reward=sparse", off],
        "shaped": ["reward=shaped", off],
        "misshaped": ["reward=misshaped", off],
        "potential": ["reward=potential", off],
        "shaped+energy": ["reward=shaped", f"env.action_penalty={action_penalty}"],
    }


# -- one run: train through the CLI, then greedy traces -----------------------------------------
def run_one(mode: str, overrides: list[str], seed: int, args: dict) -> dict:
    run_dir = Path(args["out"]) / "runs" / f"{mode}_seed{seed}"
    cmd = [
        sys.executable,
        "-m",
        "pixelreach",
        "train",
        "+experiment=reach_sac",
        *overrides,
        f"seed={seed}",
        f"train.episodes={args['episodes']}",
        f"train.checkpoint_every={args['episodes']}",
        "train.progress=false",
        "train.video_episodes=0",
        "train.torch_threads=1",
        f"hydra.run.dir={run_dir}",
        *args["extra"],
    ]
    started = time.perf_counter()
    # --reuse: a run directory with results.json has finished training; only replay it.
    if not (args.get("reuse") and (run_dir / "results.json").exists()):
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            return {"mode": mode, "seed": seed, "error": proc.stderr.strip()[-1500:]}
    results = json.loads((run_dir / "results.json").read_text())
    with open(run_dir / "episodes.csv") as f:
        rows = list(csv.DictReader(f))
    wins = [r["outcome"] == "win" for r in rows]
    greedy = greedy_traces(run_dir, args["eval_episodes"])
    return {
        "mode": mode,
        "seed": seed,
        "episodes": results["episodes"],
        "steps": results["steps"],
        "wall_seconds": results["wall_seconds"],
        "process_seconds": round(time.perf_counter() - started, 1),
        "reach_last100": results["accuracy_last100"],
        "episodes_to_95": results["episodes_to_95"],
        "final_distance_last100": results["final_distance_last100"],
        "max_tip_speed_last100": results["max_tip_speed_last100"],
        "wins": wins,
        **greedy,
        "run_dir": str(run_dir),
    }


def overshoot(distances: list[float], tolerance: float) -> float:
    """Max distance at or after the first step within ``tolerance`` (or the closest approach),
    minus the closest distance (metres); see the module docstring."""
    d = np.asarray(distances, float)
    inside = np.flatnonzero(d <= tolerance)
    t = int(inside[0]) if inside.size else int(np.argmin(d))
    return float(d[t:].max() - d.min())


def greedy_traces(run_dir: Path, episodes: int) -> dict:
    """Greedy episodes of a trained run with reach_ends_episode=False, and their figures."""
    import torch

    from pixelreach.env import PixelReachEnv
    from pixelreach.training import agents, checkpoint
    from pixelreach.training.config import Config, env_kwargs
    from pixelreach.training.episodes import play_greedy

    torch.set_num_threads(1)
    bundle = checkpoint.load(run_dir)
    cfg = Config.from_dict(bundle["config"])
    env = PixelReachEnv(**(env_kwargs(cfg) | {"reach_ends_episode": False}))
    try:
        agent = agents.restore(bundle, cfg.agent, env, "cpu", cfg.seed)
        tol = cfg.env.goal_tolerance
        traces = [
            play_greedy(env, agent, seed=10_000 + k, trace=TRACE).trace for k in range(episodes)
        ]
    finally:
        env.close()
    dist = [[step["distance"] for step in t] for t in traces]
    return {
        "goal_tolerance": tol,
        "greedy_reached": float(np.mean([min(d) <= tol for d in dist])),
        "greedy_final_distance": float(np.mean([d[-1] for d in dist])),
        "greedy_max_tip_speed": float(max(max(s["tip_speed"] for s in t) for t in traces)),
        "overshoot": float(np.mean([overshoot(d, tol) for d in dist])),
        "joint_limit_hits": float(
            np.mean([sum(s.get("joint_limit_hits", 0) for s in t) for t in traces])
        ),
        "distance_traces": dist,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pixelreach.lesson claims", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0..n-1 per mode")
    parser.add_argument("--episodes", type=int, default=300, help="training episodes per run")
    parser.add_argument("--jobs", type=int, default=2, help="runs at a time (1 thread each)")
    parser.add_argument("--eval-episodes", type=int, default=10, help="greedy episodes per run")
    parser.add_argument(
        "--action-penalty", type=float, default=0.1, help="energy penalty weight (shaped+energy)"
    )
    parser.add_argument("--out", default="outputs/claims", help="directory to write")
    parser.add_argument(
        "--reuse", action="store_true", help="keep finished runs in --out/runs, train the rest"
    )
    parser.add_argument("extra", nargs="*", help="more train.py overrides, after --")
    args = parser.parse_args(argv)
    if args.seeds < 1 or args.episodes < 1 or args.jobs < 1 or args.eval_episodes < 1:
        parser.error("--seeds, --episodes, --jobs and --eval-episodes must be >= 1")
    out = Path(args.out)
    shared = {**vars(args), "out": str(out)}
    grid = [(m, o, s) for m, o in modes(args.action_penalty).items() for s in range(args.seeds)]
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        runs = list(pool.map(run_one, *zip(*grid, strict=True), [shared] * len(grid)))
    meta = {
        "seeds": args.seeds,
        "episodes": args.episodes,
        "jobs": args.jobs,
        "eval_episodes": args.eval_episodes,
        "action_penalty": args.action_penalty,
        "overrides": ["+experiment=reach_sac", *args.extra],
        "total_wall_seconds": round(time.perf_counter() - started, 1),
        "reused": bool(args.reuse),  # then the total is this pass's, not the training's
    }
    done = report(runs, meta, out)
    print((out / "claims.md").read_text())
    for r in runs:
        if "error" in r:
            print(f"FAILED {r['mode']} seed {r['seed']}: {r['error'][-300:]}", file=sys.stderr)
    return 0 if all("error" not in r for r in runs) and done["claims"] else 1
