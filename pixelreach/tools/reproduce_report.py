"""What pixelreach-reproduce writes beside its runs: the figures, the tables' data
(<out>/data/reproduction-*.json) and <out>/reproduction.md with both. This repository's page,
docs/reproduction.md, is published from them by ``python -m docsgen.reproduction <out>``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pixelreach.tools.reproduce_runs import SOURCE, Run
from pixelreach.tools.students import TITLE as STUDENTS_TITLE
from pixelreach.tools.students import students_table
from pixelreach.tools.table_data import render_rows, rows_table, write
from pixelreach.training.files import atomic_path, write_text
from pixelreach.training.metrics import rolling_accuracy

# The report's three phases of objective 2's moving-average curve (episodes).
PHASES = ((1, 45, "exploration"), (45, 100, "transition"), (100, None, "plateau"))


def curve_band(runs: list[Run], fn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    curves = [fn(r) for r in runs]
    n = min(map(len, curves))
    stack = np.stack([c[:n] for c in curves])
    return np.arange(1, n + 1), stack.mean(0), stack.std(0)


def figures(obj1: list[Run], obj2: list[Run], rows: list[dict], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for ax, runs, title, aim in (
        (axes[0], obj1, "objective 1 (any arm part)", 100),
        (axes[1], obj2, "objective 2 (gripper base)", 200),
    ):
        x, m, s = curve_band(runs, lambda r: rolling_accuracy(list(r.wins), 100))
        ax.plot(x, m, color="C0", label="last-100 accuracy (mean of 5 seeds)")
        ax.fill_between(x, m - s, m + s, color="C0", alpha=0.2)
        ax.axhline(0.95, color="k", ls=":", lw=1)
        ax.axvline(aim, color="k", ls="--", lw=0.8, label=f"the report: > 95 % after ~{aim}")
        twin = ax.twinx()
        x, e, _ = curve_band(runs, lambda r: r.epsilon)
        twin.plot(x, e, color="C3", lw=1, label="ε")
        twin.set(ylabel="ε", ylim=(0, 1))
        ax.set(title=title, xlabel="episode", ylabel="accuracy", ylim=(0, 1.02))
        ax.legend(loc="lower right", fontsize=8)
        twin.legend(loc="center right", fontsize=8)
    fig.tight_layout()
    paths.append(_save(fig, out / "reproduction_accuracy.png"))

    fig, ax = plt.subplots(figsize=(7, 3.8))
    x, m, s = curve_band(obj2, lambda r: rolling_accuracy(list(r.wins), 50))
    for (lo, hi, name), shade in zip(PHASES, (0.12, 0.06, 0.0), strict=True):
        ax.axvspan(lo, hi or x[-1], color="k", alpha=shade, lw=0)
        ax.text((lo + (hi or x[-1])) / 2, 0.04, name, ha="center", fontsize=8)
    ax.plot(x, m, color="C0", label="success, 50-episode moving average (5 seeds)")
    ax.fill_between(x, m - s, m + s, color="C0", alpha=0.2)
    twin = ax.twinx()
    x, e, _ = curve_band(obj2, lambda r: r.epsilon)
    twin.plot(x, e, color="C3", lw=1, label="ε")
    twin.set(ylabel="ε", ylim=(0, 1))
    ax.set(
        title="objective 2, the report's three phases",
        xlabel="episode",
        ylabel="success (moving average 50)",
        ylim=(0, 1.02),
    )
    ax.legend(loc="center right", fontsize=8)
    twin.legend(loc="right", fontsize=8, bbox_to_anchor=(1.0, 0.35))
    fig.tight_layout()
    paths.append(_save(fig, out / "reproduction_phases.png"))

    fig, ax = plt.subplots(figsize=(7, 3.6))
    x = np.arange(len(rows))
    bars = (
        ("report", "report's column as accuracy", "C7"),
        ("report_as_failure", "the column as failure rate (1 − x)", "C8"),
        ("fixed", "pixelreach, fixed agent", "C0"),
        ("original", "pixelreach, original agent", "C1"),
    )
    for k, (key, label, colour) in enumerate(bars):
        err = [
            r.get(f"{key}_std", r["report_std"] if key.startswith("report") else 0) for r in rows
        ]
        ax.bar(
            x + (k - 1.5) * 0.2,
            [r[key] for r in rows],
            0.2,
            yerr=err,
            capsize=2,
            color=colour,
            label=label,
        )
    ax.set(
        xticks=x,
        xticklabels=[f"lr {r['lr']}" for r in rows],
        ylim=(0, 1.05),
        ylabel="accuracy over 100 episodes",
        title="Table 3 (objective 2, 5 seeds)",
    )
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    paths.append(_save(fig, out / "reproduction_table3.png"))
    return paths


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path


def headline_table(head: list[tuple[str, str, str]]) -> dict:
    return rows_table(
        ["the report says", "its number", "pixelreach (fixed agent, 5 seeds)"],
        [list(row) for row in head],
        source=SOURCE.format(flags="") + ": objective1 and objective2",
    )


def table3_table(rows: list[dict]) -> dict:
    mean_std = "{:.3f} ± {:.3f}"
    return rows_table(
        [
            "lr",
            {"title": "report's column", "format": "{:.3f}"},
            {"title": "read as failure rate", "format": "{:.3f}"},
            {"title": "std", "format": "{:.3f}"},
            {"title": "pixelreach fixed agent", "format": mean_std},
            {"title": "pixelreach original agent", "format": mean_std},
        ],
        [
            [
                r["lr"],
                r["report"],
                r["report_as_failure"],
                r["report_std"],
                [r["fixed"], r["fixed_std"]],
                [r["original"], r["original_std"]],
            ]
            for r in rows
        ],
        source=SOURCE.format(flags="") + ": lr_study and lr_original",
    )


TITLES = ("The report's results", "Table 3, under both readings", STUDENTS_TITLE)


def data(head: list[tuple[str, str, str]], rows: list[dict], ports: list[dict]) -> dict:
    """The page's tables as rows tables, by the names the page marks (docs/data/<name>.json)."""
    return {
        "reproduction-headline": headline_table(head),
        "reproduction-table3": table3_table(rows),
        "reproduction-students": students_table(ports),
    }


def write_report(
    head: list[tuple[str, str, str]],
    rows: list[dict],
    ports: list[dict],
    pictures: list[Path],
    out: Path,
    when: str,
    machine: str,
) -> Path:
    """<out>/data/<name>.json for each table (stamped with ``when`` and ``machine``), and
    <out>/reproduction.md: the tables and the figures, for reading the run where it is."""
    lines = ["# The report reproduced", ""]
    for (name, table), title in zip(data(head, rows, ports).items(), TITLES, strict=True):
        write({**table, "when": when, "machine": machine}, out / "data" / f"{name}.json")
        lines += [f"## {title}", "", render_rows(table), ""]
    lines += [f"![{p.stem}]({p.name})" for p in pictures]
    return write_text("\n".join(lines) + "\n", out / "reproduction.md")
