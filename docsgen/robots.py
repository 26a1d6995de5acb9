"""The robots' results table, from the run directories of their presets: one row per run.

    python train.py +experiment=<preset> seed=<s> hydra.run.dir=runs/<preset>_s<s>   (each run)
    python -m docsgen.robots runs/<preset>_s<s> ... --docs --figure docs/robots_curves.png

A row gives the robot, its DoF, the task, the agent and its observation, the held-out reach
rate at the run's last evaluation and its best one (each over train.eval_episodes placements),
the training last-100 accuracy at the end and the first episode it reached 90 %, the training
episodes and minutes the run had, and what stopped it. With ``--docs`` the table
goes to docs/data/robots-results.json, and the summary to docs/data/robots-summary.json: one
row per preset and curriculum setting, median (range) over its seeds, with the preset's target
and whether the median meets it (a verdict on 5 seeds, or on fewer where the missing seeds
could not change it). ``--figure`` draws the
learning curves (last-100 accuracy over training episodes) with the held-out evaluations on
them, one panel per summary row and one line per seed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import yaml

from docsgen.tables import _range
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

SUMMARY = [
    "preset",
    "curriculum",
    "robot",
    "DoF",
    "task",
    "agent, observation",
    "target",
    "seeds",
    "held-out reach at the last evaluation, median (range)",
    "episodes to last-100 ≥ 90 %, median (seeds that got there)",
    "training episodes",
    "minutes, median (range)",
    "verdict (median of 5 seeds)",
]
# Each preset's target as the issue that added the robots set it: the measure the median is
# taken of ("heldout": the reach rate at the last evaluation; "to_90": the episode the training
# last-100 accuracy reached 90 %), its bar, and the minutes a run may take (None: no bound).
TARGETS = {
    "arm4_task_1d": ("heldout", 0.90, 15, "≥ 90 % held-out within 1,000 episodes, 15 min"),
    "iiwa_touch": ("to_90", 1500, 20, "last-100 ≥ 90 % within 1,500 episodes, 20 min"),
    "iiwa_moving": ("heldout", 0.85, None, "≥ 85 % held-out within 3,000 episodes"),
    "iiwa_reach_sac_pixels": ("heldout", 0.90, 60, "≥ 90 % held-out within 60 min"),
    # the same task and bar, seen by a second camera from above
    "iiwa_reach_sac_2cam": ("heldout", 0.90, 60, "≥ 90 % held-out within 60 min"),
}
SEEDS_FOR_A_VERDICT = 5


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


def seen(env: dict) -> str:
    """The observation: the state, or pixels of one camera or of two."""
    two = env["obs"] == "pixels" and env.get("camera2") is not None
    return "pixels, 2 cameras" if two else env["obs"]


def preset_of(run: Path) -> str:
    overrides = yaml.safe_load((run / ".hydra" / "overrides.yaml").read_text())
    preset = next((o.split("=", 1)[1] for o in overrides if "experiment=" in o), None)
    if preset is None:  # no preset: the keys it set, but the run's own bookkeeping
        keep = ("seed=", "hydra.", "train.")
        preset = " ".join(o for o in overrides if not o.startswith(keep))
    return preset.strip()


def row(run: Path) -> list:
    results = json.loads((run / "results.json").read_text())
    cfg, history = results["config"], results.get("eval_history") or []
    preset = preset_of(run)
    rates = [rate for _, rate, _ in history]  # (episode, reach rate, curriculum level)
    heldout = f"{rates[-1]:.2f} ({max(rates):.2f})" if rates else "—"
    kind = cfg["agent"].get("kind", "dqn")
    return [
        f"`{preset}`{' (curriculum)' if cfg['train']['curriculum'] else ''}, {cfg['seed']}",
        cfg["env"]["robot"],
        cfg["env"]["dof"],
        task_of(cfg["env"]),
        f"{kind}, {seen(cfg['env'])}",
        heldout,
        f"{results['accuracy_last100']:.2f}",
        results["episodes_to_90"] or "—",
        results["episodes"],
        f"{results['wall_seconds'] / 60:.1f}",
        results["stopped_by"],
    ]


def groups(runs: list[Path]) -> dict[tuple[str, bool], list[Path]]:
    """The runs by preset and curriculum setting, in the order they first appear."""
    out: dict[tuple[str, bool], list[Path]] = {}
    for run in runs:
        cfg = json.loads((run / "results.json").read_text())["config"]
        out.setdefault((preset_of(run), bool(cfg["train"]["curriculum"])), []).append(run)
    return out


def _stat(values: list[float], fmt: str) -> str:
    """Median (range), as every results table writes it."""
    if not values:
        return "—"
    return _range({"min": min(values), "median": float(np.median(values)), "max": max(values)}, fmt)


def verdict(preset: str, heldout: list[float], to_90: list, minutes: list[float]) -> str:
    """Met or not met by the median of the seeds, against the preset's bar. With fewer seeds
    than SEEDS_FOR_A_VERDICT, a verdict only where the missing seeds could not change it, at
    their best (held-out 1.0, 90 % at once, no time) or at their worst (0.0, never, endless).
    A seed that never reached 90 % counts as never."""
    if preset not in TARGETS:
        return "no target"
    missing = SEEDS_FOR_A_VERDICT - len(minutes)
    if missing <= 0:
        return _judged(preset, heldout, to_90, minutes)
    best = _judged(
        preset, heldout + [1.0] * missing, to_90 + [0] * missing, minutes + [0.0] * missing
    )
    worst = _judged(
        preset, heldout + [0.0] * missing, to_90 + [None] * missing, minutes + [np.inf] * missing
    )
    seeds = f"{len(minutes)} of {SEEDS_FOR_A_VERDICT} seeds"
    if best.startswith("not met"):
        return f"not met, decided on {seeds}: no other seeds could lift the median"
    if worst == "met":
        return f"met, decided on {seeds}: no other seeds could sink the median"
    return f"not judged: {seeds}"


def _judged(preset: str, heldout: list[float], to_90: list, minutes: list[float]) -> str:
    measure, bar, bound, _ = TARGETS[preset]
    if measure == "heldout":
        ok = bool(heldout) and float(np.median(heldout)) >= bar
    else:
        episodes = [e if e is not None else float("inf") for e in to_90]
        ok = float(np.median(episodes)) <= bar
    if bound is not None and float(np.median(minutes)) > bound:
        return "not met: over its minutes" if ok else "not met"
    return "met" if ok else "not met"


def summary_row(preset: str, curriculum: bool, runs: list[Path]) -> list:
    results = [json.loads((run / "results.json").read_text()) for run in runs]
    cfg = results[0]["config"]
    heldout = [r["eval_history"][-1][1] for r in results if r.get("eval_history")]
    to_90 = [r["episodes_to_90"] for r in results]
    reached = [e for e in to_90 if e is not None]
    minutes = [r["wall_seconds"] / 60 for r in results]
    episodes = sorted({r["episodes"] for r in results})
    return [
        f"`{preset}`",
        "on" if curriculum else "off",
        cfg["env"]["robot"],
        cfg["env"]["dof"],
        task_of(cfg["env"]),
        f"{cfg['agent'].get('kind', 'dqn')}, {seen(cfg['env'])}",
        TARGETS[preset][3] if preset in TARGETS else "—",
        ", ".join(str(r["config"]["seed"]) for r in results),
        _stat(heldout, "{:.2f}"),
        f"{_stat(reached, '{:.0f}')} ({len(reached)}/{len(results)})",
        "–".join(map(str, (episodes[0], episodes[-1]) if len(episodes) > 1 else episodes)),
        _stat(minutes, "{:.1f}"),
        verdict(preset, heldout, to_90, minutes),
    ]


def figure(runs: list[Path], path: Path) -> None:
    """One panel per preset and curriculum setting, one line per seed, the held-out
    evaluations as dots of the seed's colour."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pixelreach.training.metrics import rolling_accuracy

    panels = groups(runs)
    cols = min(4, len(panels))
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.2 * rows), squeeze=False)
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    for ax, ((preset, curriculum), members) in zip(axes.flat, panels.items(), strict=False):
        for k, run in enumerate(members):
            colour = f"C{k % 10}"
            lines = (run / "episodes.csv").read_text().splitlines()
            outcome = lines[0].split(",").index("outcome")
            wins = [line.split(",")[outcome] == "win" for line in lines[1:]]
            results = json.loads((run / "results.json").read_text())
            seed, history = results["config"]["seed"], results.get("eval_history") or []
            curve = rolling_accuracy(wins, 100)
            ax.plot(np.arange(1, len(wins) + 1), curve, color=colour, lw=1, label=f"seed {seed}")
            if history:
                episodes, rates, _ = zip(*history, strict=True)
                ax.plot(episodes, rates, "o", color=colour, markersize=2.5, alpha=0.7)
        title = preset + (" (curriculum)" if curriculum else "")
        ax.set_title(title if len(title) < 40 else title[:37] + "...", fontsize=9)
        ax.set_xlabel("training episode")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="lower right")
    for ax in axes[:, 0]:
        ax.set_ylabel("last-100 (lines), held-out (dots)", fontsize=8)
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
        summary = rows_table(
            SUMMARY,
            [summary_row(*key, members) for key, members in groups(args.runs).items()],
            source=table["source"],
            machine=args.machine,
            note=f"Verdicts need {SEEDS_FOR_A_VERDICT} seeds, or fewer where the missing seeds "
            "could not change the median at their best or their worst; a seed that never "
            "reached 90 % counts as never in the median of episodes to 90 %. " + args.note,
        )
        data = Path(__file__).resolve().parents[1] / "docs" / "data"
        for name, content in (("robots-results", table), ("robots-summary", summary)):
            (data / f"{name}.json").write_text(dumps(content))
            print(f"wrote {data / name}.json", file=sys.stderr)
    if args.figure:
        figure(args.runs, args.figure)
        print(f"wrote {args.figure}", file=sys.stderr)


if __name__ == "__main__":
    main()
