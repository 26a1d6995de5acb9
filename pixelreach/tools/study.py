"""Summarise a Hydra sweep: a table in the form of the report's Table 3 and its figures.

    pixelreach-study outputs/multirun/2026-12-13_20-00-00
    pixelreach-study latest            # the newest sweep under outputs/multirun
    pixelreach-study DIR --ignore train.episodes   # not grouped by a key
    pixelreach-study DIR --budget-minutes 30  # each run's held-out figures by 30 min of training
    pixelreach-study DIR --by-episode 400     # ... and by its training episode 400

Reads every job directory (results.json, the TensorBoard events, .hydra/overrides.yaml: the
job's own overrides, which a resume leaves as they were), groups the jobs by the swept keys other
than the seed, train.progress/train.resume and any --ignore'd (a job that did not name one by the
value it ran with; a key without which no group mixes runs of different configs, such as a
preset some runs named and others spelled out, is dropped), and writes study.md,
study.csv, accuracy_last100.png and success_ma50.png into the sweep directory, and
eval_reach_rate.png with the eval columns when the runs evaluated on held-out targets
(train.eval_every), and the median of evaluate.py's reach rates where it was run on the jobs
(their eval_clean.json). Failed, unfinished, missing and damaged jobs (a file that cannot be
read: one line naming it) are named, never fatal.
``--table PATH`` also writes the table as a results table's data (pixelreach.tools.table_data):
in this repository ``--table docs/data/NAME.json``, from which ``python -m docsgen.tables``
renders the pages that mark ``table:NAME``.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from pixelreach.tools import args as a
from pixelreach.tools import table_data
from pixelreach.tools.jobs import Damaged, Job, load, read_job
from pixelreach.tools.study_figures import write_figures
from pixelreach.tools.study_heldout import heldout_columns, mean
from pixelreach.training.files import write_csv, write_text
from pixelreach.training.metrics import rolling_accuracy

REPLICATE_KEYS = ("seed",)  # swept to repeat a setting, not to compare settings
BOOKKEEPING_KEYS = ("train.progress", "train.resume")  # change how a run is kept, not its result


def expected_jobs(sweep_dir: Path) -> int | None:
    """Grid size from multirun.yaml (command-line lists and hydra.sweeper.params), if a grid."""
    spec = sweep_dir / "multirun.yaml"
    if not spec.is_file():
        return None
    hydra = load(spec).get("hydra") or {}  # Damaged: the study names it and counts no grid
    if "optuna" in str(hydra.get("sweeper", {}).get("_target_", "")):
        return None
    axes = {}
    for item in hydra.get("overrides", {}).get("task", []):
        key, _, value = item.partition("=")
        axes[key] = len(value.split(","))
    for key, value in (hydra.get("sweeper", {}).get("params") or {}).items():
        axes.setdefault(key, len(str(value).split(",")))
    return math.prod(axes.values()) if axes else None


def _job_number(path: Path) -> tuple[float, str]:
    """Hydra names job directories <job number>_<overrides>: sort them in launch order."""
    head = path.name.split("_", 1)[0]
    return (int(head) if head.isdigit() else float("inf"), path.name)


def swept_keys(jobs: list[Job]) -> list[str]:
    keys = sorted({k for j in jobs for k in j.overrides})
    return [k for k in keys if len({j.value(k) for j in jobs}) > 1]


def needless_keys(jobs: list[Job], keys: list[str], leave_out: tuple[str, ...]) -> set[str]:
    """The keys the grouping can do without: grouped by the others alone, no group would hold
    runs that ran with different configs (but for the ``leave_out`` keys). Such a key is a
    preset that some runs named and others spelled out value by value, or one that goes with
    another key's values. Keys with fewer values are tried first; nothing is dropped where a
    run recorded no config."""
    configs = [job.ran_with(leave_out) for job in jobs]
    if None in configs:
        return set()
    kept = list(keys)
    for key in sorted(keys, key=lambda k: (len({j.value(k) for j in jobs}), k)):
        trial = [k for k in kept if k != key]
        groups: dict[tuple, set[str]] = {}
        for job, config in zip(jobs, configs, strict=True):
            groups.setdefault(tuple(job.value(k) for k in trial), set()).add(config)
        if all(len(ran) == 1 for ran in groups.values()):
            kept = trial
    return set(keys) - set(kept)


def summarise(
    sweep_dir: Path,
    ignore: tuple[str, ...] = (),
    budget_minutes: float | None = None,
    by_episode: int | None = None,
) -> dict:
    """The jobs grouped by their swept keys, less the needless ones and the ``ignore``d; with
    ``budget_minutes`` (``by_episode``), the held-out figures within that much training time
    (those training episodes) too."""
    dirs = sorted((p for p in sweep_dir.iterdir() if (p / ".hydra").is_dir()), key=_job_number)
    every = [read_job(p) for p in dirs]
    jobs = [j for j in every if j.status != "damaged"]  # what it named is unknown: in no group
    skip = REPLICATE_KEYS + BOOKKEEPING_KEYS + tuple(ignore)
    keys = [k for k in swept_keys(jobs) if k not in skip]
    keys = [k for k in keys if k not in needless_keys(jobs, keys, skip)]
    groups: dict[tuple, list[Job]] = {}
    for job in jobs:
        groups.setdefault(tuple(job.value(k) for k in keys), []).append(job)
    rows = []
    for value, members in groups.items():
        done = [j for j in members if j.status == "finished"]
        acc = [j.results["accuracy_last100"] for j in done]
        row = {
            **dict(zip(keys, value, strict=True)),
            "mean_accuracy": mean(acc),
            "std": float(np.std(acc)) if acc else None,
            "runs": len(done),
        }
        for n in (100, 200):  # the report's checkpoints: ~100 runs (arm), ~200 (gripper)
            at = [float(rolling_accuracy(j.wins, 100)[n - 1]) for j in done if len(j.wins) >= n]
            row[f"accuracy_at_{n}"] = mean(at)
            row[f"std_at_{n}"] = float(np.std(at)) if at else None
        for level in (80, 90, 95):
            reached = [j.results.get(f"episodes_to_{level}") for j in done]
            reached = [e for e in reached if e is not None]
            row[f"mean_episodes_to_{level}"] = mean(reached)
            row[f"reached_{level}"] = f"{len(reached)}/{len(done)}"
        row.update(heldout_columns(done, budget_minutes, by_episode))
        minutes = [j.results["wall_seconds"] / 60 for j in done if "wall_seconds" in j.results]
        row["median_wall_minutes"] = float(np.median(minutes)) if minutes else None
        row["mean_final_distance"] = mean([j.results.get("final_distance_last100") for j in done])
        row["mean_max_tip_speed"] = mean([j.results.get("max_tip_speed_last100") for j in done])
        row["failed"] = sum(j.status == "failed" for j in members)
        row["unfinished"] = sum(j.status in ("unfinished", "not started") for j in members)
        rows.append(row)
    damaged = [j.error for j in every if j.status == "damaged"]
    try:
        expected = expected_jobs(sweep_dir)
    except Damaged as err:
        expected = None
        damaged.append(str(err))
    return {
        "keys": keys,
        "rows": rows,
        "jobs": every,
        "missing": max(0, expected - len(every)) if expected else 0,
        "damaged": damaged,  # one line each: the path and the fault
    }


def _fmt(v) -> str:
    if v is None:
        return "–"
    return f"{v:.3f}" if isinstance(v, float) else str(v)


def write_tables(summary: dict, sweep_dir: Path) -> tuple[Path, Path]:
    rows = summary["rows"]
    cols = list(dict.fromkeys(c for r in rows for c in r))  # eval columns: only some groups
    rows = [{c: r.get(c) for c in cols} for r in rows]
    write_csv(rows, sweep_dir / "study.csv")
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(r[c]) for c in cols) + " |" for r in rows]
    problems = [j for j in summary["jobs"] if j.status != "finished"]
    others = [d for d in summary.get("damaged", []) if d not in {j.error for j in problems}]
    if problems or summary["missing"] or others:
        lines += ["", "Jobs not in the table:"]
        lines += [
            f"- {j.path.name}: {j.status}" + (f" ({j.error})" if j.error else "") for j in problems
        ]
        if summary["missing"]:
            lines.append(f"- {summary['missing']} job(s) of the grid have no directory (missing)")
        lines += [f"- damaged: {d}" for d in others]  # multirun.yaml: no grid to count
    write_text("\n".join(lines) + "\n", sweep_dir / "study.md")
    return sweep_dir / "study.md", sweep_dir / "study.csv"


def docs_table(
    summary: dict,
    sweep_dir: Path,
    columns: list[str] | None = None,
    note: str | None = None,
    table: str = "PATH",
) -> dict:
    """study.md's table as a rows table (pixelreach.tools.table_data), for ``--table``: the
    grouping keys and ``columns`` (every column when None), ``note`` kept beside it."""
    from pixelreach.tools.bench_env import cpu_name, now
    from pixelreach.tools.table_data import rows_table

    rows = summary["rows"]
    cols = list(dict.fromkeys(c for r in rows for c in r))
    if columns is not None:
        unknown = [c for c in columns if c not in cols]
        if unknown:
            raise ValueError(f"--columns {' '.join(unknown)}: not in the table ({', '.join(cols)})")
        cols = [*summary["keys"], *(c for c in columns if c not in summary["keys"])]
    floats = {c for c in cols if any(isinstance(r.get(c), float) for r in rows)}

    def cell(v, c):
        return v if isinstance(v, float) or (isinstance(v, int) and c not in floats) else _fmt(v)

    return rows_table(
        [{"title": c, "format": "{:.3f}"} if c in floats else c for c in cols],
        [[cell(r.get(c), c) for c in cols] for r in rows],
        source=f"pixelreach-study {sweep_dir} --table {table}",
        when=now(),
        machine=cpu_name(),
        **({"note": note} if note else {}),
    )


def latest_sweep(root: Path = Path("outputs/multirun")) -> Path:
    sweeps = sorted(p for p in root.glob("*") if p.is_dir())
    if not sweeps:
        raise FileNotFoundError(f"no sweep under {root}")
    return sweeps[-1]


def build_parser() -> a.Parser:
    parser = a.Parser(
        prog="pixelreach-study",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("sweep_dir", help="a multirun directory, or 'latest'")
    parser.add_argument(
        "--ignore", nargs="+", default=[], metavar="KEY", help="swept keys not to group by"
    )
    table_data.add_flag(parser, "the table")
    parser.add_argument(
        "--columns", nargs="+", metavar="COLUMN", help="with --table: only these columns"
    )
    parser.add_argument("--note", help="with --table: a note kept with the data (the command...)")
    parser.add_argument(
        "--budget-minutes",
        type=a.Positive(525_600),  # train.max_minutes' bound: a year
        metavar="M",
        help="also the held-out figures each run had within M minutes of training wall time",
    )
    parser.add_argument(
        "--by-episode",
        type=a.EPISODES,
        metavar="E",
        help="also the held-out figures each run had by training episode E",
    )
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as refused:  # main returns its exit code, as for the checks below
        return refused.code
    try:
        sweep = latest_sweep() if args.sweep_dir == "latest" else Path(args.sweep_dir)
        if not sweep.is_dir():
            raise FileNotFoundError(f"no such sweep directory: {sweep}")
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    summary = summarise(sweep, tuple(args.ignore), args.budget_minutes, args.by_episode)
    for line in summary["damaged"]:  # each named; the rest is summarised all the same
        print(f"error: damaged, left out: {line}", file=sys.stderr)
    if not summary["jobs"]:
        print(f"error: no Hydra job directories in {sweep}", file=sys.stderr)
        return 2
    md, _ = write_tables(summary, sweep)
    print(md.read_text(), end="")
    figures = ", ".join(p.name for p in write_figures(summary, sweep))
    print(f"wrote {sweep}/study.md, study.csv, {figures}")
    if args.table:
        try:
            data = docs_table(summary, sweep, args.columns, args.note, args.table)
        except ValueError as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        print(f"wrote {table_data.write(data, args.table)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
