"""The env benchmark and the helpers every benchmark shares (machine, clock, interleaving):
the leaf of pixelreach/tools' bench modules, which import it and never each other in a circle.

``bench_env`` times ``env.step`` of the default PixelReach-v0 (64x64 TinyRenderer camera, random
actions, resets included) against the bare ``getCameraImage`` call the env makes for each frame,
in one process. Their ratio says how much of a step is not rendering: physics, contacts, reward
and bookkeeping.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

ENV_TARGETS = {
    "steps_per_s_floor": 300.0,  # below this a laptop run of the report takes too long
    "steps_per_s_aim": 1000.0,
    "step_over_render_max": 1.2,  # a step should cost little more than its frame
}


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
        "cpu": cpu_name(),
        "cpu_count": os.cpu_count(),
        "affinity_cpus": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "python": sys.version.split()[0],
        "pybullet": of("pybullet"),
        "torch": of("torch"),
    }


def cpu_name() -> str:
    """The CPU's model name and its widest vector units (what decides the kernels' rounding):
    "AMD EPYC (AVX-512)", "Intel Xeon ... (AVX-512, AMX)"; the platform's name elsewhere."""
    name, flags = platform.processor() or platform.machine(), set()
    try:
        lines = Path("/proc/cpuinfo").read_text(errors="replace").splitlines()
    except OSError:
        lines = []
    for line in lines:
        if line.startswith("model name"):
            name = line.split(":", 1)[1].strip()
        elif line.startswith("flags"):
            flags = set(line.split(":", 1)[1].split())
            break
    units = [label for flag, label in (("avx512f", "AVX-512"), ("avx2", "AVX2")) if flag in flags]
    units = units[:1] + (["AMX"] if "amx_tile" in flags else [])
    return f"{name} ({', '.join(units)})" if units else name


def interleave(blocks: dict[str, Callable[[], float]], repeats: int) -> dict[str, list[float]]:
    """Run each block once per repeat, in turn; each returns its own per-item seconds."""
    out: dict[str, list[float]] = {name: [] for name in blocks}
    for _ in range(repeats):
        for name, block in blocks.items():
            out[name].append(block())
    return out


def timed_calls(call: Callable[[], object], n: int) -> Callable[[], float]:
    """A block for interleave(): ``n`` calls of ``call``; it returns the seconds per call."""

    def run() -> float:
        t0 = time.perf_counter()
        for _ in range(n):
            call()
        return (time.perf_counter() - t0) / n

    return run


def now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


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
    config = {"env": "PixelReach-v0", "frame": [spec.height, spec.width, 3]}
    config |= step_config(steps, repeats, warmup, seed)
    return report("env", config, results, ENV_TARGETS, checks)


def step_config(steps: int, repeats: int, warmup: int, seed: int) -> dict:
    """The settings of an interleaved env.step benchmark, as its report records them."""
    return {
        "renderer": "tiny",
        "steps_per_repeat": steps,
        "repeats": repeats,
        "warmup": warmup,
        "seed": seed,
        "statistic": "median over repeats (ratio: median of per-repeat ratios)",
    }


def report(benchmark: str, config: dict, results: dict, targets: dict, checks: dict) -> dict:
    """A benchmark's JSON report: what ran, its figures, its targets and the machine."""
    return {
        "benchmark": benchmark,
        "time": now(),
        "config": config,
        "results": results,
        "targets": dict(targets),
        "pass": checks,
        "machine": machine_info(),
    }
