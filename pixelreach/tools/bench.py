"""Speed benchmarks: figures printed and written to a JSON file, never asserted in a test.

    pixelreach-bench env [--steps N] [--repeats R] [--out PATH]
    pixelreach-bench learn [--seeds ...] [--jobs 2] [-- train.py overrides]
    pixelreach-bench sac [--seeds ...] [--episodes 300] [-- train.py overrides]
    pixelreach-bench learner [--repeats 5] [--no-sb3] [--no-lstm]   (see bench_learner.py)
    pixelreach-bench shortest [--random 20] [--runs RUN ...] [-- train.py overrides]

``env`` times ``env.step`` of the default PixelReach-v0 (64x64 TinyRenderer camera, random
actions, resets included) against the bare ``getCameraImage`` call the env makes for each frame,
in one process. Their ratio says how much of a step is not rendering: physics, contacts, reward
and bookkeeping. Each subcommand is a ``cmd_*`` function registered in :func:`build_parser`.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from pixelreach.training.files import write_json

ENV_TARGETS = {
    "steps_per_s_floor": 300.0,  # below this a laptop run of the report takes too long
    "steps_per_s_aim": 1000.0,
    "step_over_render_max": 1.2,  # a step should cost little more than its frame
}


# -- helpers shared by the subcommands ------------------------------------------------------------
def machine_info() -> dict[str, Any]:
    from importlib.metadata import PackageNotFoundError, version

    def of(package: str) -> str:
        try:
            return version(package)
        except PackageNotFoundError:
            return "unknown"

    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "affinity_cpus": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "python": sys.version.split()[0],
        "pybullet": of("pybullet"),
        "torch": of("torch"),
    }


def interleave(blocks: dict[str, Callable[[], float]], repeats: int) -> dict[str, list[float]]:
    """Run each block once per repeat, in turn; each returns its own per-item seconds."""
    out: dict[str, list[float]] = {name: [] for name in blocks}
    for _ in range(repeats):
        for name, block in blocks.items():
            out[name].append(block())
    return out


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


# -- env: step rate vs bare render rate -----------------------------------------------------------
def bench_env(steps: int = 2000, repeats: int = 5, seed: int = 0, warmup: int = 200) -> dict:
    """Median steps/s and renders/s over ``repeats`` interleaved blocks of ``steps`` calls."""
    import gymnasium as gym
    import numpy as np

    import pixelreach  # noqa: F401  (registers PixelReach-v0)

    env = gym.make("PixelReach-v0")
    base = env.unwrapped
    spec = base.camera.spec
    view, proj = base.camera.view, base.camera.proj  # the matrices the env renders frames with
    rng = np.random.default_rng(seed)
    n_actions = int(env.action_space.n)
    episodes = 0

    def run_steps(n: int) -> float:
        nonlocal episodes
        actions = rng.integers(n_actions, size=n).tolist()  # drawn outside the timed loop
        t0 = time.perf_counter()
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
                episodes += 1
        return time.perf_counter() - t0

    def run_renders(n: int) -> float:
        render = base.sim.render
        t0 = time.perf_counter()
        for _ in range(n):
            render(spec.width, spec.height, view, proj)
        return time.perf_counter() - t0

    try:
        env.reset(seed=seed)
        run_steps(warmup)
        run_renders(warmup)
        episodes = 0
        step_times, render_times = [], []
        for _ in range(repeats):  # interleaved, so drifts in machine load hit both alike
            step_times.append(run_steps(steps) / steps)
            render_times.append(run_renders(steps) / steps)
    finally:
        env.close()

    step_s, render_s = statistics.median(step_times), statistics.median(render_times)
    # Each repeat times its steps and its renders back to back, so their ratio sees one machine
    # load; the median of those paired ratios is steadier than a ratio of medians on a busy box.
    paired = [s / r for s, r in zip(step_times, render_times, strict=True)]
    ratio = statistics.median(paired)
    results = {
        "steps_per_s": 1.0 / step_s,
        "step_ms": step_s * 1e3,
        "renders_per_s": 1.0 / render_s,
        "render_ms": render_s * 1e3,
        "step_over_render": ratio,
        "non_render_ms": (step_s - render_s) * 1e3,
        "repeat_steps_per_s": [1.0 / t for t in step_times],
        "repeat_renders_per_s": [1.0 / t for t in render_times],
        "repeat_step_over_render": paired,
        "episodes": episodes,
    }
    checks = {
        "steps_per_s_floor": results["steps_per_s"] >= ENV_TARGETS["steps_per_s_floor"],
        "steps_per_s_aim": results["steps_per_s"] >= ENV_TARGETS["steps_per_s_aim"],
        "step_over_render_max": ratio <= ENV_TARGETS["step_over_render_max"],
    }
    return {
        "benchmark": "env",
        "time": _now(),
        "config": {
            "env": "PixelReach-v0",
            "frame": [spec.height, spec.width, 3],
            "renderer": "tiny",
            "steps_per_repeat": steps,
            "repeats": repeats,
            "warmup": warmup,
            "seed": seed,
            "statistic": "median over repeats (ratio: median of per-repeat ratios)",
        },
        "results": results,
        "targets": dict(ENV_TARGETS),
        "pass": checks,
        "machine": machine_info(),
    }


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
    from pixelreach.tools.bench_learn import bench_learn, print_learn

    episodes = {"arm": args.episodes_arm, "gripper": args.episodes_gripper}
    report = bench_learn(
        args.seeds,
        args.jobs,
        {o: episodes[o] for o in args.objectives},
        Path(args.out).with_suffix(""),
        args.overrides,
    )
    report = {"benchmark": "learn", "when": _now(), "machine": machine_info(), **report}
    print_learn(report)
    print(f"  wrote {write_json(report, args.out)}")
    return 0 if all("error" not in r for r in report["runs"]) else 1


def cmd_sac(args: argparse.Namespace) -> int:
    from pixelreach.tools.bench_sac import bench_sac, compose, print_sac
    from pixelreach.training.preflight import Refused, refuse

    try:
        base = compose(args.overrides)
    except Refused as err:
        refuse(err)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    report = bench_sac(args.seeds, args.episodes, base, args.overrides, out)
    report = {**report, "when": _now(), "machine": machine_info()}
    print_sac(report)
    print(f"  wrote {write_json(report, out)}")
    return 0


# -- command line ---------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pixelreach-bench",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    env = sub.add_parser("env", help="env.step rate vs the bare render rate")
    env.add_argument("--steps", type=int, default=2000, help="calls per repeat (default 2000)")
    env.add_argument("--repeats", type=int, default=5, help="repeats, median taken (default 5)")
    env.add_argument("--seed", type=int, default=0)
    env.add_argument("--out", default="outputs/bench/env.json", help="JSON file to write")
    env.set_defaults(func=cmd_env)

    learn = sub.add_parser("learn", help="both objectives x seeds through train.py")
    learn.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    learn.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    learn.add_argument("--episodes-arm", type=int, default=200)
    learn.add_argument("--episodes-gripper", type=int, default=300)
    learn.add_argument("--objectives", nargs="+", default=["arm", "gripper"])
    learn.add_argument("--out", default="outputs/bench/learn.json", help="JSON file to write")
    learn.add_argument("overrides", nargs="*", help="extra train.py overrides, after --")
    learn.set_defaults(func=cmd_learn)

    sac = sub.add_parser("sac", help="our SAC beside Stable-Baselines3's (pip install .[sb3])")
    sac.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    sac.add_argument(
        "--episodes", type=int, default=300, help="our episodes; SB3 gets as many steps"
    )
    sac.add_argument("--out", default="outputs/bench/sac.json", help="JSON file to write")
    sac.add_argument("overrides", nargs="*", help="train.py overrides after +experiment=reach_sac")
    sac.set_defaults(func=cmd_sac)

    from pixelreach.tools import bench_learner, shortest

    bench_learner.add_parser(sub)
    shortest.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
