"""The study's figures: one curve per group of a sweep (tools/study.py's summary), mean ± std
over its seeds, for the training accuracy, the success rate and the held-out evaluations."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from pixelreach.tools.jobs import Job
from pixelreach.training.files import atomic_path
from pixelreach.training.metrics import rolling_accuracy


def write_figures(summary: dict, sweep_dir: Path) -> list[Path]:
    """One curve per group, mean ± std over its seeds. With two or more swept keys, one panel per
    value of the key with the fewest values (objective=arm,gripper: two panels), so that no
    panel holds more curves than it has colours for."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys, out = summary["keys"], []
    facet = min(keys, key=lambda k: len({r[k] for r in summary["rows"]})) if len(keys) > 1 else None
    panels = sorted({r[facet] for r in summary["rows"]}) if facet else [None]
    rest = [k for k in keys if k != facet]
    lines = list(dict.fromkeys(tuple(r[k] for k in rest) for r in summary["rows"]))
    palette = plt.cm.tab10.colors if len(lines) <= 10 else plt.cm.tab20.colors
    colours = dict(zip(lines, itertools.cycle(palette)))
    curves: list[tuple[str, int | None, str]] = [
        ("accuracy_last100", 100, "accuracy over the last 100 episodes"),
        ("success_ma50", 50, "success, 50-episode moving average"),
    ]
    if any(j.results and j.results.get("eval_history") for j in summary["jobs"]):
        curves.append(("eval_reach_rate", None, "held-out greedy reach rate"))
    for name, window, ylabel in curves:
        fig, axes = plt.subplots(
            1, len(panels), figsize=(6.4 * len(panels), 3.8), squeeze=False, sharey=True
        )
        for ax, panel in zip(axes[0], panels, strict=True):
            for value in _group_values(summary):
                if facet and value[keys.index(facet)] != panel:
                    continue
                x, stack = _curves(_members(summary, value), window)
                if stack is None:
                    continue
                mean, std = stack.mean(0), stack.std(0)
                line = tuple(v for k, v in zip(keys, value, strict=True) if k != facet)
                label = ", ".join(f"{k}={v}" for k, v in zip(rest, line, strict=True)) or "all runs"
                ax.plot(x, mean, color=colours[line], label=f"{label} (n={len(stack)})")
                ax.fill_between(x, mean - std, mean + std, color=colours[line], alpha=0.15)
            ax.set(xlabel="episode", ylim=(0, 1.02), title=f"{facet}={panel}" if facet else "")
            ax.grid(alpha=0.3)
            if ax.lines:  # no job had these episodes: an empty panel, no legend to draw
                ax.legend(fontsize=8)
        axes[0][0].set_ylabel(ylabel)
        fig.tight_layout()
        path = sweep_dir / f"{name}.png"
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120)
        plt.close(fig)
        out.append(path)
    return out


def _curves(jobs: list[Job], window: int | None) -> tuple[np.ndarray, np.ndarray | None]:
    """(x, one row per job): the rolling accuracy over ``window`` episodes, or with window None
    the held-out evaluations (x = the episodes they followed), cut to the shortest job."""
    if window is None:
        histories = [h for h in (j.results.get("eval_history") for j in jobs) if h]
        if not histories:
            return np.zeros(0), None
        n = min(map(len, histories))
        x = np.array([episode for episode, _, _ in histories[0][:n]])
        return x, np.array([[rate for _, rate, _ in h[:n]] for h in histories])
    rows = [rolling_accuracy(j.wins, window) for j in jobs if j.wins]
    if not rows:
        return np.zeros(0), None
    n = min(map(len, rows))
    return np.arange(1, n + 1), np.stack([r[:n] for r in rows])


def _group_values(summary: dict) -> list[tuple]:
    return [tuple(r[k] for k in summary["keys"]) for r in summary["rows"]]


def _members(summary: dict, value: tuple) -> list[Job]:
    return [
        j
        for j in summary["jobs"]
        if j.status == "finished" and tuple(j.value(k) for k in summary["keys"]) == value
    ]
