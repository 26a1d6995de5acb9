"""The sim gap with SAC: a policy trained on the clean arm and one trained with domain
randomization, each evaluated greedily on every sim-gap preset.

    python -m pixelreach.lesson simgap [--seeds 3] [--episodes 300] [--eval-episodes 50]
                                       [--jobs 2] [--out outputs/simgap_sac] [--reuse]
                                       [-- overrides]

Training is ``+experiment=reach_sac reward=shaped`` (the point task) through train.py, plus the
overrides; the randomized policy adds ``env.domain_randomization=true`` (a new perturbed arm
each episode, within the default preset's deviations). Evaluation is evaluate.py's, on presets
none, mild, default and harsh. Writes simgap.md / simgap.csv / simgap.json: reach rate per
policy and preset, median (range) over seeds. --reuse keeps the runs already in --out/runs.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from pixelreach.env.simgap import PRESETS
from pixelreach.training.files import write_csv, write_json, write_text

POLICIES = {"clean": [], "randomized": ["env.domain_randomization=true"]}


def run_one(policy: str, seed: int, args: dict) -> dict:
    from pixelreach.training.evaluate import EvalConfig, evaluate

    run_dir = Path(args["out"]) / "runs" / f"{policy}_seed{seed}"
    cmd = [
        sys.executable,
        "-m",
        "pixelreach",
        "train",
        "+experiment=reach_sac",
        "reward=shaped",
        *POLICIES[policy],
        f"seed={seed}",
        f"train.episodes={args['episodes']}",
        "train.progress=false",
        "train.torch_threads=1",
        f"hydra.run.dir={run_dir}",
        *args["extra"],
    ]
    # --reuse: a run directory with results.json has finished training; only evaluate it.
    if not (args.get("reuse") and (run_dir / "results.json").exists()):
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            return {"policy": policy, "seed": seed, "error": proc.stderr.strip()[-1500:]}
    reach = {}
    for preset in PRESETS:
        res = evaluate(
            EvalConfig(checkpoint=str(run_dir), episodes=args["eval_episodes"], sim_gap=preset)
        )
        reach[preset] = res["reach_rate"]
    return {"policy": policy, "seed": seed, "reach_rate": reach, "run_dir": str(run_dir)}


def table(runs: list[dict]) -> list[dict]:
    rows = []
    for policy in POLICIES:
        ok = [r for r in runs if r["policy"] == policy and "error" not in r]
        row = {"policy": policy, "runs": len(ok)}
        for preset in PRESETS:
            vals = [r["reach_rate"][preset] for r in ok]
            row[preset] = statistics.median(vals) if vals else None
            row[f"{preset}_range"] = [min(vals), max(vals)] if vals else None
        rows.append(row)
    return rows


def markdown(rows: list[dict], meta: dict) -> str:
    lines = [
        "# SAC across the sim gap: greedy reach rate, median (range) over seeds",
        "",
        f"{meta['seeds']} seeds x {meta['episodes']} training episodes, "
        f"{meta['eval_episodes']} greedy episodes per preset; overrides {meta['overrides']}.",
        "",
        "| policy | runs | " + " | ".join(PRESETS) + " |",
        "|" + "---|" * (len(PRESETS) + 2),
    ]
    for row in rows:
        cells = []
        for p in PRESETS:
            v, rng = row[p], row[f"{p}_range"]
            cells.append("n/a" if v is None else f"{v:.2f} ({rng[0]:.2f}-{rng[1]:.2f})")
        lines.append(f"| {row['policy']} | {row['runs']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pixelreach.lesson simgap", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=300, help="training episodes per run")
    parser.add_argument("--eval-episodes", type=int, default=50, help="greedy episodes / preset")
    parser.add_argument("--jobs", type=int, default=2, help="runs at a time (1 thread each)")
    parser.add_argument("--out", default="outputs/simgap_sac", help="directory to write")
    parser.add_argument(
        "--reuse", action="store_true", help="keep finished runs in --out/runs, train the rest"
    )
    parser.add_argument("extra", nargs="*", help="more train.py overrides, after --")
    args = parser.parse_args(argv)
    if min(args.seeds, args.episodes, args.eval_episodes, args.jobs) < 1:
        parser.error("--seeds, --episodes, --eval-episodes and --jobs must be >= 1")
    out = Path(args.out)
    shared = {**vars(args), "out": str(out)}
    grid = [(p, s) for p in POLICIES for s in range(args.seeds)]
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        runs = list(pool.map(run_one, *zip(*grid, strict=True), [shared] * len(grid)))
    rows = table(runs)
    meta = {
        "seeds": args.seeds,
        "episodes": args.episodes,
        "eval_episodes": args.eval_episodes,
        "overrides": ["+experiment=reach_sac", "reward=shaped", *args.extra],
        "total_wall_seconds": round(time.perf_counter() - started, 1),
    }
    out.mkdir(parents=True, exist_ok=True)
    write_csv([{k: v for k, v in r.items()} for r in rows], out / "simgap.csv")
    write_text(markdown(rows, meta), out / "simgap.md")
    write_json({**meta, "table": rows, "runs": runs}, out / "simgap.json")
    print((out / "simgap.md").read_text())
    failed = [r for r in runs if "error" in r]
    for r in failed:
        print(f"FAILED {r['policy']} seed {r['seed']}: {r['error'][-300:]}", file=sys.stderr)
    return 1 if failed else 0
