"""The report reproduced from one command: its sessions, its lr study, the original agent's.

    pixelreach-reproduce [--out outputs/reproduce] [--students] [--stage NAME]

Runs, through the installed training app (Hydra multiruns, two jobs at a time):
  objective1   objective=arm,      seeds 0-4, 200 episodes (the report: > 95 % after ~100 runs)
  objective2   objective=gripper,  seeds 0-4, 300 episodes (> 95 % after ~200; 80 % overall at 230)
  lr_study     the report's Table 3 with the fixed agent: lr 0.1 / 0.01 / 0.001 x 5 seeds x 100
  lr_original  the same with every quirk of the original agent on (+quirks=all)
  students     with --students: the other ports' published settings (+student=...), seeds 0-4
  students_slow  only as --stage students_slow: S2H-Mobile's objective 2 (+student=s2h_gripper),
               seeds 0-4, hours a seed
then writes <out>/reproduction.md with its figures, and its tables' data to
<out>/data/reproduction-*.json (pixelreach.tools.table_data). ``--stage students`` (or
students_slow) into an --out of its own writes the students' table alone. Every run is seeded,
so a second run prints the same numbers. (In the repository, ``make reproduce`` also publishes
the run into docs/ with ``python -m docsgen.reproduction <out>``.)
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pixelreach.tools import args as a
from pixelreach.tools.bench_env import cpu_name, now
from pixelreach.tools.reproduce_report import figures, write_report
from pixelreach.tools.reproduce_runs import Run, at, cumulative, read_runs
from pixelreach.tools.students import STUDENTS_RUN, STUDENTS_SLOW, students, write_students
from pixelreach.training.files import write_json
from pixelreach.training.metrics import episodes_to

SEEDS = "0,1,2,3,4"
STAGES = {
    "objective1": ["objective=arm", f"seed={SEEDS}", "train.episodes=200"],
    "objective2": ["objective=gripper", f"seed={SEEDS}", "train.episodes=300"],
    "lr_study": ["+experiment=lr_study"],
    "lr_original": ["+experiment=lr_study", "+quirks=all"],
    "students": [f"+student={','.join(STUDENTS_RUN)}", f"seed={SEEDS}"],  # with --students only
    "students_slow": [f"+student={','.join(STUDENTS_SLOW)}", f"seed={SEEDS}"],  # named only
}
JOBS = {
    "objective1": 5,
    "objective2": 5,
    "lr_study": 15,
    "lr_original": 15,
    "students": 35,
    "students_slow": 5,
}
STUDENT_STAGES = ("students", "students_slow")  # read into the students' table
REPORT_STAGES = [n for n in STAGES if n not in STUDENT_STAGES]  # what the report's tables read

# The report's Table 3 (objective 2, 5 trials of 100 runs): lr -> (average result, std).
TABLE3 = {"0.1": (0.726, 0.115), "0.01": (0.198, 0.185), "0.001": (0.402, 0.288)}


def run_stage(name: str, out: Path, bar: tqdm, extra: list[str]) -> Path:
    """One multirun into out/<name>; the bar advances as its jobs finish."""
    sweep = out / name
    cmd = [sys.executable, "-m", "pixelreach", "train", "-m", *STAGES[name], *extra]
    cmd += ["train.video_episodes=0", f"hydra.sweep.dir={sweep}"]
    log = out / f"{name}.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    done_before = bar.n
    with open(log, "w") as f:
        proc = subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT)
        while proc.poll() is None:
            time.sleep(1.0)
            bar.n = done_before + len(list(sweep.glob("*/results.json")))
            bar.refresh()
    bar.n = max(bar.n, done_before + JOBS[name])
    bar.refresh()
    if proc.returncode != 0:
        raise RuntimeError(f"stage {name} failed (exit {proc.returncode}); see {log}")
    return sweep


def first_point(overrides: list[str]) -> list[str]:
    """A sweep's first job's overrides (``seed=0,1`` -> ``seed=0``): what a check composes."""
    return [o.split(",", 1)[0] for o in overrides]


def check(stages: list[str], extra: list[str]) -> None:
    """Each stage's first job composed and validated with ``extra``, as train would: Refused
    before any stage starts (train refuses every job of a sweep alike)."""
    from pixelreach.cli.checks import Refused, config_of

    for name in stages:
        try:
            config_of([*first_point(STAGES[name]), *extra, "train.video_episodes=0"])
        except Refused as err:
            raise Refused(f"stage {name}: {err}") from None


def mean_std(values) -> tuple[float, float, int]:
    values = [v for v in values if v is not None]
    if not values:
        return float("nan"), float("nan"), 0
    return float(np.mean(values)), float(np.std(values)), len(values)


def fmt(stat: tuple[float, float, int], pct: bool = True) -> str:
    m, s, n = stat
    if n == 0:
        return "never"
    return f"{m:.1%} ± {s:.1%}" if pct else f"{m:.0f} ± {s:.0f} (n={n})"


def headline(obj1: list[Run], obj2: list[Run]) -> list[tuple[str, str, str]]:
    """(what the report says, its number, pixelreach's figure over 5 seeds)."""

    def reached(runs, level):
        return [episodes_to(list(r.wins), level) for r in runs]

    def final(runs):
        return [r.results["accuracy_last100"] for r in runs]

    return [
        ("objective 1 eventually over 95 % (last 100)", "> 95 %", fmt(mean_std(final(obj1)))),
        (
            "objective 1 over 95 % after ~100 runs: last-100 at episode 100",
            "95 %",
            fmt(mean_std([at(r, 100) for r in obj1])),
        ),
        (
            "objective 1: episodes to 95 % (last 100)",
            "~100",
            fmt(mean_std(reached(obj1, 0.95)), pct=False),
        ),
        ("objective 2 eventually over 95 % (last 100)", "> 95 %", fmt(mean_std(final(obj2)))),
        (
            "objective 2 over 95 % after ~200 runs: last-100 at episode 200",
            "95 %",
            fmt(mean_std([at(r, 200) for r in obj2])),
        ),
        (
            "objective 2: episodes to 95 % (last 100)",
            "~200",
            fmt(mean_std(reached(obj2, 0.95)), pct=False),
        ),
        (
            "objective 2: overall (cumulative) success after 230 runs",
            "80 %",
            fmt(mean_std([cumulative(r, 230) for r in obj2])),
        ),
    ]


def table3(fixed: list[Run], original: list[Run]) -> list[dict]:
    rows = []
    for lr, (value, std) in TABLE3.items():
        row = {"lr": lr, "report": value, "report_std": std, "report_as_failure": 1 - value}
        for name, runs in (("fixed", fixed), ("original", original)):
            m, s, n = mean_std(
                [
                    r.results["accuracy_last100"]
                    for r in runs
                    if float(r.overrides["lr"]) == float(lr)
                ]
            )
            row[name], row[f"{name}_std"], row[f"{name}_runs"] = m, s, n
        rows.append(row)
    return rows


def missing_stages(out: Path, stages: list[str]) -> list[str]:
    """The report's stages that neither run now nor have runs in ``out``; none where the
    students' stages are all there will be (their table is written alone)."""
    have = set(stages) | {n for n in STAGES if (out / n).is_dir()}
    missing = [n for n in REPORT_STAGES if n not in have]
    return [] if have and have <= set(STUDENT_STAGES) else missing


def students_only(out: Path) -> bool:
    """An --out with the students' runs and none of the report's: their table is written alone."""
    has_students = any((out / n).is_dir() for n in STUDENT_STAGES)
    return has_students and not any((out / n).is_dir() for n in REPORT_STAGES)


def student_runs(out: Path) -> list[Run]:
    """The runs of both students' stages that ``out`` holds."""
    return [run for n in STUDENT_STAGES if (out / n).is_dir() for run in read_runs(out / n)]


def chosen_stages(args: argparse.Namespace) -> list[str]:
    """The stages named by --stage, else the report's and, with --students, the students':
    students_slow runs only when named."""
    return args.stage or [*REPORT_STAGES, *(["students"] if args.students else [])]


def build_parser() -> a.Parser:
    parser = a.Parser(
        prog="pixelreach-reproduce",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--out", default="outputs/reproduce", help="where runs and page go")
    parser.add_argument("--reuse", action="store_true", help="only rebuild the page from --out")
    parser.add_argument(
        "--students", action="store_true", help="also run the student ports' presets (5 seeds)"
    )
    parser.add_argument(
        "--stage",
        action="append",
        choices=list(STAGES),
        help="run only this stage (repeatable), keeping the others' runs in --out",
    )
    parser.add_argument("overrides", nargs="*", help="extra training overrides for every stage")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    from pixelreach.cli.checks import Refused, refuse

    out = Path(args.out)
    started = time.perf_counter()
    stages = chosen_stages(args)
    try:  # every argument checked before a stage starts or a file is written
        if not args.reuse:
            check(stages, args.overrides)
        missing = missing_stages(out, [] if args.reuse else stages)
        if missing and args.reuse:
            raise Refused(f"--reuse: {out} holds no {', '.join(missing)} runs to read")
        if missing:
            raise Refused(
                f"{out} would hold no {', '.join(missing)} runs for the report: "
                "run them too (--stage), or the students stage alone into an --out of its own"
            )
    except Refused as err:
        refuse(err)
    if not args.reuse:
        for name in stages:  # a stage's runs are replaced whole
            if (out / name).exists():
                shutil.rmtree(out / name)
        with tqdm(total=sum(JOBS[n] for n in stages), unit="run", desc="reproduce") as bar:
            for name in stages:
                bar.set_postfix(stage=name)
                try:
                    run_stage(name, out, bar, args.overrides)
                except RuntimeError as err:  # its log has the job's own lines
                    bar.close()
                    print(f"error: {err}", file=sys.stderr)
                    return 1
    if students_only(out):
        ports = students(student_runs(out))
        md = write_students(ports, out, now(), cpu_name())
        print(f"  wrote {md} (the students' table alone) in {time.perf_counter() - started:.0f} s")
        return 0
    obj1, obj2 = read_runs(out / "objective1"), read_runs(out / "objective2")
    head = headline(obj1, obj2)
    rows = table3(read_runs(out / "lr_study"), read_runs(out / "lr_original"))
    pictures = figures(obj1, obj2, rows, out)
    ports = students(student_runs(out))
    md = write_report(head, rows, ports, pictures, out, now(), cpu_name())
    write_json(
        {
            "headline": head,
            "table3": rows,
            "students": ports,
            "seconds": time.perf_counter() - started,
        },
        out / "reproduction.json",
    )
    for what, theirs, ours in head:
        print(f"  {what:<64} report {theirs:>7}   pixelreach {ours}")
    for r in rows:
        print(
            f"  Table 3 lr {r['lr']:<6} report {r['report']:.3f} "
            f"(as failure {r['report_as_failure']:.3f})"
            f"   fixed {r['fixed']:.3f} ± {r['fixed_std']:.3f}   original {r['original']:.3f} ± "
            f"{r['original_std']:.3f}"
        )
    print(f"  wrote {md} in {time.perf_counter() - started:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
