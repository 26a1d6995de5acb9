"""The robots' results table, from the run directories of their presets: one row per run.

    python train.py +experiment=<preset> seed=<s> hydra.run.dir=runs/<preset>_s<s>   (each run)
    python -m docsgen.robots runs/<preset>_s<s> ... --docs --figure docs/robots_curves.png

A row gives the robot, its DoF, the task, the agent and its observation, the held-out reach
rate at the run's last evaluation and its best one (each over train.eval_episodes placements),
the training last-100 accuracy at the end and the first episode it reached 90 %, the training
episodes and minutes the run had, and what stopped it. With ``--docs`` the table
goes to docs/data/robots-results.json; ``--figure`` draws each run's learning curve (last-100
accuracy over training episodes) with its held-out evaluations on it, one panel per run.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import yaml

from pixelreach.tools.bench_env import cpu_name
from pixelreach.tools.table_data import dumps, rows_table

COLUMNS = [
    "preset, seed",
    "robot",
    "DoF",
    "task",
    "agent, observation",
    "held-out reach: last (best) evaluation",
    "training last-100 at the end",
    "episodes to last-100 ≥ 90 %",
    "training episodes",
    "minutes",
    "stopped by",
]


def task_of(env: dict) -> str:
    if env["task"] != "tube":
        return f"{env['task']}, objective {env['objective']}"
    if env["target_placement"] == "annulus":
        where = "annulus"
    elif env["target_speed"]:
        where = f"moving at {env['target_speed']:g} m/s"
    else:
        where = "randomized on the line" if env["target_randomize"] else "fixed"
    return f"tube {where}, objective {env['objective']}"


def row(run: Path) -> list:
    results = json.loads((run / "results.json").read_text())
    cfg, history = results["config"], results.get("eval_history") or []
    overrides = yaml.safe_load((run / ".hydra" / "overrides.yaml").read_text())
    preset = next((o.split("=", 1)[1] for o in overrides if "experiment=" in o), None)
    if preset is None:  # no preset: the keys it set, but the run's own bookkeeping
        keep = ("seed=", "hydra.", "train.")
        preset = " ".join(o for o in overrides if not o.startswith(keep))
    rates = [rate for _, rate, _ in history]  # (episode, reach rate, curriculum level)
    heldout = f"{rates[-1]:.2f} ({max(rates):.2f})" if rates else "—"
    kind = cfg["agent"].get("kind", "dqn")
    return [
        f"`{preset.strip()}`, {cfg['seed']}",
        cfg["env"]["robot"],
        cfg["env"]["dof"],
        task_of(cfg["env"]),
        f"{kind}, {cfg['env']['obs']}",
        heldout,
        f"{results['accuracy_last100']:.2f}",
        results["episodes_to_90"] or "—",
        results["episodes"],
        f"{results['wall_seconds'] / 60:.1f}",
        results["stopped_by"],
    ]


def figure(runs: list[Path], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pixelreach.training.metrics import rolling_accuracy

    cols = min(4, len(runs))
    rows = -(-len(runs) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.2 * rows), squeeze=False)
    for ax in axes.flat[len(runs) :]:
        ax.set_visible(False)
    for ax, run in zip(axes.flat, runs, strict=False):
        lines = (run / "episodes.csv").read_text().splitlines()
        outcome = lines[0].split(",").index("outcome")
        wins = [line.split(",")[outcome] == "win" for line in lines[1:]]
        ax.plot(np.arange(1, len(wins) + 1), rolling_accuracy(wins, 100), label="last-100")
        history = json.loads((run / "results.json").read_text()).get("eval_history") or []
        if history:
            episodes, rates, _ = zip(*history, strict=True)
            ax.plot(episodes, rates, "o", markersize=3, label="held-out")
        ax.set_title(row(run)[0].replace("`", ""), fontsize=9)
        ax.set_xlabel("training episode")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("reach rate")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--docs", action="store_true")
    parser.add_argument("--figure", type=Path, help="the learning curves' PNG")
    parser.add_argument("--machine", default=f"{cpu_name()}, 2 cores")
    parser.add_argument("--note", default="", help="how the runs were made, for the table")
    args = parser.parse_args()
    rows = [row(run) for run in args.runs]
    for r in rows:
        print(" | ".join(map(str, r)))
    if args.docs:
        names = " ".join(f"runs/{run.name}" for run in args.runs)
        table = rows_table(
            COLUMNS,
            rows,
            source="python train.py +experiment=<preset> seed=<seed> "
            "hydra.run.dir=runs/<preset>_s<seed> for each row, then "
            f"python -m docsgen.robots {names} --docs",
            machine=args.machine,
            note=args.note,
        )
        out = Path(__file__).resolve().parents[1] / "docs" / "data" / "robots-results.json"
        out.write_text(dumps(table))
        print(f"wrote {out}", file=sys.stderr)
    if args.figure:
        figure(args.runs, args.figure)
        print(f"wrote {args.figure}", file=sys.stderr)


if __name__ == "__main__":
    main()
