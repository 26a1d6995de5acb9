"""The learning benchmark: both objectives x 5 seeds through the installed training app.

    pixelreach-bench learn [--seeds 0 1 2 3 4] [--jobs 2] [-- extra overrides]

Each run is ``python -m pixelreach train objective=<o> seed=<s> train.episodes=<n>`` in its own
directory under outputs/bench/learn/<time>/; the figures come from its results.json and
episodes.csv.
"""

from __future__ import annotations

import csv
import json
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from pixelreach.training.metrics import rolling_accuracy

# The floors (rubric in episodes) and the project's aims.
TARGETS = {
    "arm": {"floor": ("episodes_to_90", 300), "aim": ("accuracy_at_100", 0.98)},
    "gripper": {"floor": ("episodes_to_80", 600), "aim": ("accuracy_at_200", 0.95)},
}


def run_one(objective: str, seed: int, episodes: int, out: Path, extra: list[str]) -> dict:
    run_dir = out / f"{objective}_seed{seed}"
    cmd = [
        sys.executable,
        "-m",
        "pixelreach",
        "train",
        f"objective={objective}",
        f"seed={seed}",
        f"train.episodes={episodes}",
        "train.progress=false",
        "train.video_episodes=0",
        f"train.checkpoint_every={episodes}",
        f"hydra.run.dir={run_dir}",
        *extra,
    ]
    started = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        return {"objective": objective, "seed": seed, "error": proc.stderr.strip()[-2000:]}
    results = json.loads((run_dir / "results.json").read_text())
    with open(run_dir / "episodes.csv") as f:
        outcomes = [row["outcome"] for row in csv.DictReader(f)]
    wins = [o == "win" for o in outcomes]
    acc = rolling_accuracy(wins, 100)
    return {
        "objective": objective,
        "seed": seed,
        "episodes": results["episodes"],
        "steps": results["steps"],
        "wall_seconds": results["wall_seconds"],
        "process_seconds": round(time.perf_counter() - started, 1),
        "steps_per_second": results["steps_per_second"],
        "accuracy_last100": results["accuracy_last100"],
        "accuracy_at_100": float(acc[99]) if len(acc) >= 100 else None,
        "accuracy_at_200": float(acc[199]) if len(acc) >= 200 else None,
        **{f"episodes_to_{p}": results[f"episodes_to_{p}"] for p in (80, 90, 95)},
        "outcomes_per_episode": outcomes,
        "run_dir": str(run_dir),
    }


def _meets(run: dict, key: str, bound) -> bool:
    value = run.get(key)
    if value is None:
        return False
    return value <= bound if key.startswith("episodes_to") else value >= bound


def aggregate(runs: list[dict]) -> dict:
    out = {}
    for objective in sorted({r["objective"] for r in runs}):
        ok = [r for r in runs if r["objective"] == objective and "error" not in r]
        row = {"runs": len(ok)}
        for key in (
            "accuracy_at_100",
            "accuracy_at_200",
            "accuracy_last100",
            "episodes_to_80",
            "episodes_to_90",
            "episodes_to_95",
            "wall_seconds",
            "steps_per_second",
        ):
            values = [r[key] for r in ok if r.get(key) is not None]
            row[key] = (
                {
                    "median": statistics.median(values),
                    "min": min(values),
                    "max": max(values),
                    "n": len(values),
                }
                if values
                else None
            )
        for level, (key, bound) in TARGETS[objective].items():
            row[f"{level}: {key} {'<=' if key.startswith('episodes') else '>='} {bound}"] = (
                f"{sum(_meets(r, key, bound) for r in ok)}/{len(ok)} seeds"
            )
        out[objective] = row
    return out


def bench_learn(
    seeds: list[int], jobs: int, episodes: dict[str, int], out: Path, extra: list[str]
) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    grid = [(o, s) for o in episodes for s in seeds]
    started = time.perf_counter()
    with ThreadPoolExecutor(max_workers=jobs) as pool:  # each run is its own process
        runs = list(pool.map(lambda g: run_one(g[0], g[1], episodes[g[0]], out, extra), grid))
    return {
        "jobs_in_parallel": jobs,
        "overrides": extra,
        "episodes": episodes,
        "total_wall_seconds": round(time.perf_counter() - started, 1),
        "summary": aggregate(runs),
        "runs": runs,
    }


def print_learn(report: dict) -> None:
    print(
        f"pixelreach learning benchmark: {report['jobs_in_parallel']} runs at a time, "
        f"total {report['total_wall_seconds']} s, overrides {report['overrides'] or 'none'}"
    )
    for objective, row in report["summary"].items():
        print(f"  objective={objective} ({row['runs']} seeds)")
        for key, value in row.items():
            if isinstance(value, dict):
                print(
                    f"    {key:<20} median {value['median']:.3g}  "
                    f"range {value['min']:.3g}-{value['max']:.3g}  (n={value['n']})"
                )
            elif key != "runs":
                print(f"    {key:<40} {value}")
    for run in report["runs"]:
        if "error" in run:
            print(f"  FAILED {run['objective']} seed {run['seed']}: {run['error'][-300:]}")
