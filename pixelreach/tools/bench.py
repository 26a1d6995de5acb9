"""Speed benchmarks: figures printed and written to a JSON file, never asserted in a test.

    pixelreach-bench env [--steps N] [--repeats R] [--out PATH]
    pixelreach-bench robots [--steps N] [--repeats R] [--out PATH]   (bench_robots.py)
    pixelreach-bench learn [--seeds ...] [--jobs 2] [--table PATH] [-- train.py overrides]
    pixelreach-bench sac [--seeds ...] [--episodes 300] [--table PATH] [-- train.py overrides]
    pixelreach-bench sac-pixels [--seeds ...] [--steps 3000] [--table PATH]  (bench_sac_pixels)
    pixelreach-bench learner [--repeats 5] [--no-sb3] [--no-lstm]   (see bench_learner.py)
    pixelreach-bench backward [--repeats 7] [--updates 200] [--table PATH]  (bench_backward)
    pixelreach-bench shortest [--random 20] [--runs RUN ...] [-- train.py overrides]

``env`` is bench_env.py's; each subcommand is a ``cmd_*`` function registered in
:func:`build_parser`. ``--table PATH`` also writes the figures as a results table's data
(pixelreach/tools/table_data.py), for a page that shows them: in this repository
``--table docs/data/<name>.json``, then ``python -m docsgen.tables``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pixelreach.tools import args as a
from pixelreach.tools import table_data
from pixelreach.tools.bench_env import bench_env, machine_info, now
from pixelreach.training.files import write_json


def print_env(report: dict) -> None:
    r, t, ok, cfg, m = (report[k] for k in ("results", "targets", "pass", "config", "machine"))
    verdict = {True: "pass", False: "FAIL"}
    floor, aim, ratio_max = (
        t["steps_per_s_floor"],
        t["steps_per_s_aim"],
        t["step_over_render_max"],
    )
    rows = [
        (
            "env.step",
            f"{r['steps_per_s']:.0f} /s",
            f">= {floor:.0f} floor",
            verdict[ok["steps_per_s_floor"]],
        ),
        ("", "", f">= {aim:.0f} aim", verdict[ok["steps_per_s_aim"]]),
        ("bare render", f"{r['renders_per_s']:.0f} /s", "", ""),
        ("step / render (ms)", f"{r['step_ms']:.3f} / {r['render_ms']:.3f}", "", ""),
        (
            "step / render",
            f"{r['step_over_render']:.2f}",
            f"<= {ratio_max:.1f}",
            verdict[ok["step_over_render_max"]],
        ),
    ]
    print(
        f"pixelreach env benchmark: {cfg['env']}, {cfg['frame'][1]}x{cfg['frame'][0]} "
        f"{cfg['renderer']}, median of {cfg['repeats']} x {cfg['steps_per_repeat']} calls, "
        f"{r['episodes']} episodes"
    )
    print(
        f"  machine: {m['platform']}, {m['cpu_count']} cpus, python {m['python']}, "
        f"pybullet {m['pybullet']}"
    )
    print(f"  {'measure':<20}{'value':>16}  {'target':<14}result")
    for name, value, target, result in rows:
        print(f"  {name:<20}{value:>16}  {target:<14}{result}")


def cmd_env(args: argparse.Namespace) -> int:
    report = bench_env(steps=args.steps, repeats=args.repeats, seed=args.seed)
    print_env(report)
    path = write_json(report, args.out)
    print(f"  wrote {path}")
    return 0


def cmd_learn(args: argparse.Namespace) -> int:
    from pixelreach.cli.checks import Refused, config_of, refuse
    from pixelreach.tools.bench_learn import bench_learn, print_learn

    episodes = {"arm": args.episodes_arm, "gripper": args.episodes_gripper}
    for objective in args.objectives:  # the overrides, as each run gets them, before any runs
        try:
            config_of(
                [f"objective={objective}", f"train.episodes={episodes[objective]}", *args.overrides]
            )
        except Refused as err:
            refuse(Refused(f"objective={objective}: {err}"))
    report = bench_learn(
        args.seeds,
        args.jobs,
        {o: episodes[o] for o in args.objectives},
        Path(args.out).with_suffix("") / now().replace(":", "-"),  # a fresh directory per bench
        args.overrides,
    )
    report = {"benchmark": "learn", "when": now(), "machine": machine_info(), **report}
    print_learn(report)
    print(f"  wrote {write_json(report, args.out)}")
    failed = [r for r in report["runs"] if "error" in r]
    if args.table and failed:
        print(f"  {args.table} not written: {len(failed)} runs failed", file=sys.stderr)
    elif args.table:  # the whole report: a table renderer of its own reads it
        print(f"  wrote {table_data.write(report, args.table)}")
    return 1 if failed else 0


def cmd_sac(args: argparse.Namespace) -> int:
    from pixelreach.cli.checks import Refused, refuse
    from pixelreach.tools.bench_sac import bench_sac, compose, print_sac

    try:
        base = compose(args.overrides)
    except Refused as err:
        refuse(err)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    report = bench_sac(args.seeds, args.episodes, base, args.overrides, out)
    report = {**report, "when": now(), "machine": machine_info()}
    print_sac(report)
    print(f"  wrote {write_json(report, out)}")
    if args.table:  # the rows of docs/lesson.md's table
        from pixelreach.tools.bench_sac import docs_table

        print(f"  wrote {table_data.write(docs_table(report, args.table), args.table)}")
    return 0


# -- command line ---------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = a.Parser(
        prog="pixelreach-bench",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    env = sub.add_parser("env", help="env.step rate vs the bare render rate")
    env.add_argument("--steps", type=a.STEPS, default=2000, help="calls per repeat (default 2000)")
    env.add_argument(
        "--repeats", type=a.REPEATS, default=5, help="repeats, median taken (default 5)"
    )
    env.add_argument("--seed", type=a.SEED, default=0)
    env.add_argument("--out", default="outputs/bench/env.json", help="JSON file to write")
    env.set_defaults(func=cmd_env)

    learn = sub.add_parser("learn", help="both objectives x seeds through train.py")
    learn.add_argument("--seeds", type=a.SEED, nargs="+", default=[0, 1, 2, 3, 4])
    learn.add_argument("--jobs", type=a.JOBS, default=2, help="runs at a time (default 2)")
    learn.add_argument("--episodes-arm", type=a.EPISODES, default=200)
    learn.add_argument("--episodes-gripper", type=a.EPISODES, default=300)
    learn.add_argument(
        "--objectives", nargs="+", choices=("arm", "gripper"), default=["arm", "gripper"]
    )
    learn.add_argument("--out", default="outputs/bench/learn.json", help="JSON file to write")
    table_data.add_flag(learn, "the report")
    learn.add_argument("overrides", nargs="*", help="extra train.py overrides, after --")
    learn.set_defaults(func=cmd_learn)

    sac = sub.add_parser("sac", help="our SAC beside Stable-Baselines3's (pip install .[sb3])")
    sac.add_argument("--seeds", type=a.SEED, nargs="+", default=[0, 1, 2])
    sac.add_argument(
        "--episodes", type=a.EPISODES, default=300, help="our episodes; SB3 gets as many steps"
    )
    sac.add_argument("--out", default="outputs/bench/sac.json", help="JSON file to write")
    table_data.add_flag(sac, "a row per seed and the medians")
    sac.add_argument("overrides", nargs="*", help="train.py overrides after +experiment=reach_sac")
    sac.set_defaults(func=cmd_sac)

    from pixelreach.tools import (
        bench_backward,
        bench_learner,
        bench_robots,
        bench_sac_pixels,
        shortest,
    )

    bench_robots.add_parser(sub)
    bench_sac_pixels.add_parser(sub)
    bench_learner.add_parser(sub)
    bench_backward.add_parser(sub)
    shortest.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
