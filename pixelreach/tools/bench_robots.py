"""``env.step`` of every robot, side by side: each robot's env with all its joints controlled
(64 x 64 TinyRenderer camera, random discrete moves, resets included), timed in interleaved
blocks in one process so that a busy machine slows them alike, and each robot's step time over
the Udacity arm's, per repeat, the median of those paired ratios reported."""

from __future__ import annotations

import os
import statistics
import time

from pixelreach.tools.bench_env import interleave, report, step_config

ROBOT_TARGETS = {
    "steps_per_s_min": 1000.0,  # every robot, one core
    "step_over_udacity_max": 1.3,  # a robot's step time over the Udacity arm's
}
REFERENCE = "udacity"


def bench_robots(steps: int = 1000, repeats: int = 5, seed: int = 0, warmup: int = 100) -> dict:
    import numpy as np

    from pixelreach.env import PixelReachEnv
    from pixelreach.sim import ROBOTS

    names = [REFERENCE, *(n for n in ROBOTS.names() if n != REFERENCE)]
    envs = {n: PixelReachEnv(robot=n, dof=max(ROBOTS[n].controlled)) for n in names}
    rng = np.random.default_rng(seed)

    def run(env, n: int) -> float:
        actions = rng.integers(env.action_space.n, size=n).tolist()  # drawn outside the clock
        t0 = time.perf_counter()
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
        return (time.perf_counter() - t0) / n

    try:
        for env in envs.values():
            env.reset(seed=seed)
            run(env, warmup)
        blocks = {name: (lambda env=env: run(env, steps)) for name, env in envs.items()}
        times = interleave(blocks, repeats)
    finally:
        for env in envs.values():
            env.close()
    results = {}
    for name in names:
        paired = [t / u for t, u in zip(times[name], times[REFERENCE], strict=True)]
        step_s = statistics.median(times[name])
        results[name] = {
            "dof": max(ROBOTS[name].controlled),
            "steps_per_s": 1.0 / step_s,
            "step_ms": step_s * 1e3,
            "step_over_udacity": statistics.median(paired),
            "repeat_steps_per_s": [1.0 / t for t in times[name]],
        }
    checks = {
        name: r["steps_per_s"] >= ROBOT_TARGETS["steps_per_s_min"]
        and r["step_over_udacity"] <= ROBOT_TARGETS["step_over_udacity_max"]
        for name, r in results.items()
    }
    config = {"frame": [64, 64, 3], **step_config(steps, repeats, warmup, seed)}
    out = report("robots", config, results, ROBOT_TARGETS, checks)
    out["load_average"] = os.getloadavg()[0]  # 1 minute, as the last repeat ended: how busy
    return out


def print_robots(report: dict) -> None:
    t = report["targets"]
    print(
        f"pixelreach robot benchmark: env.step, 64x64 tiny, median of "
        f"{report['config']['repeats']} x {report['config']['steps_per_repeat']} steps"
    )
    print(f"  {'robot':<10}{'dof':>4}{'steps/s':>10}{'ms':>8}{'/ udacity':>11}  result")
    for name, r in report["results"].items():
        verdict = "pass" if report["pass"][name] else "FAIL"
        print(
            f"  {name:<10}{r['dof']:>4}{r['steps_per_s']:>10.0f}{r['step_ms']:>8.3f}"
            f"{r['step_over_udacity']:>11.2f}  {verdict}"
        )
    print(
        f"  targets: >= {t['steps_per_s_min']:.0f} steps/s, <= "
        f"{t['step_over_udacity_max']:.1f}x the Udacity arm's step time"
    )


def add_parser(sub) -> None:
    from pixelreach.tools import args as a

    p = sub.add_parser("robots", help="env.step of every robot beside the Udacity arm's")
    p.add_argument("--steps", type=a.STEPS, default=1000, help="steps per repeat (default 1000)")
    p.add_argument("--repeats", type=a.REPEATS, default=5, help="repeats, median taken")
    p.add_argument("--seed", type=a.SEED, default=0)
    p.add_argument("--out", default="outputs/bench/robots.json", help="JSON file to write")
    from pixelreach.tools.table_data import add_flag

    add_flag(p, "a row per robot")
    p.set_defaults(func=cmd_robots)


def cmd_robots(args) -> int:
    from pixelreach.training.files import write_json

    report = bench_robots(steps=args.steps, repeats=args.repeats, seed=args.seed)
    print_robots(report)
    print(f"  wrote {write_json(report, args.out)}")
    if args.table:
        from pixelreach.tools import table_data

        print(f"  wrote {table_data.write(docs_table(report, args.table), args.table)}")
    return 0


def docs_table(report: dict, table: str) -> dict:
    from pixelreach.tools.table_data import rows_table

    c, t = report["config"], report["targets"]
    rows = [
        [name, r["dof"], round(r["steps_per_s"]), round(r["step_ms"], 3), r["step_over_udacity"]]
        for name, r in report["results"].items()
    ]
    return rows_table(
        [
            "robot",
            "DoF",
            "env.step per s",
            "ms per step",
            {"title": "over the Udacity arm's step", "format": "{:.2f}"},
        ],
        rows,
        source=f"pixelreach-bench robots --steps {c['steps_per_repeat']} --repeats "
        f"{c['repeats']} --table {table}",
        machine=f"{report['machine']['cpu']}, {report['machine']['cpu_count']} cores",
        note=f"64 x 64 TinyRenderer frames, random moves, resets included; median of "
        f"{c['repeats']} interleaved repeats (the ratio: median of per-repeat ratios); targets "
        f">= {t['steps_per_s_min']:.0f} steps/s and <= {t['step_over_udacity_max']}x; the "
        f"machine's load average was {report['load_average']:.1f} as they ended",
        time=report["time"],
    )
