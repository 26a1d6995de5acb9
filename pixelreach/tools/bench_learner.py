"""The learner benchmark: what one DQN update costs, and what that does to agent steps/s.

    pixelreach-bench learner [--repeats 5] [--no-sb3] [--no-lstm] [--out PATH]

Everything is timed side by side in one process, interleaved (variant A's block, then B's, ...,
repeated), and reported as medians over the repeats, so a drift in the load of a shared machine
hits every variant alike:

* ``update``: ms per learn() at the report's batch 8, one thread, for the default agent, each
  speed switch (channels_last, fused Adam against foreach Adam, bf16 autocast) and their mix;
* ``act``: ms per greedy act() at batch 1, and the bare forward under no_grad vs inference_mode;
* ``train``: agent steps/s of short real training runs (``training.loop.train``) at the
  defaults and with the speed switches;
* ``sb3`` and ``lstm`` (bench_loops.py): pixelreach against Stable-Baselines3's DQN at SB3's
  settings (CnnPolicy, batch 32, Adam, a target network, train_freq 1, gradient_steps 1, same
  learning_starts and buffer size), 2 threads each, on ``gymnasium.make("PixelReach-v0")``, the
  same env steps each ("SB3 default CnnPolicy" is SB3's NatureCNN, a bigger net; "SB3 +
  pixelreach net" swaps in this project's trunk as the features extractor with a linear head,
  the like-for-like comparison); and the LSTM agent's steps/s on the arm, defaults and burn-in.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch

from pixelreach.dqn import DQNAgent, DQNConfig
from pixelreach.tools.bench_env import interleave, timed_calls
from pixelreach.tools.bench_loops import EnvLoop, bench_lstm, bench_sb3, make_env
from pixelreach.tools.filled import filled_agent


def _median_ms(times: list[float]) -> float:
    return round(statistics.median(times) * 1e3, 3)


# -- update and act at batch 8 --------------------------------------------------------------------
# "_relu_copies": the ReLUs as they were before (out of place), for the before/after ratio.
BEFORE = "fp32 before (NCHW weights, ReLU copies)"
DEFAULTS = "fp32 defaults (channels_last, ReLU in place)"
UPDATE_VARIANTS: dict[str, dict[str, Any]] = {
    BEFORE: {"channels_last": False, "_relu_copies": True},
    DEFAULTS: {},
    "bf16": {"bf16": True},
    "Adam foreach": {"optimizer": "Adam"},
    "Adam fused": {"optimizer": "Adam", "fused_optimizer": True},
    "Adam fused + bf16": {"optimizer": "Adam", "fused_optimizer": True, "bf16": True},
}


def _variant_agent(kw: dict[str, Any], batch: int) -> DQNAgent:
    kw = dict(kw)
    relu_copies = kw.pop("_relu_copies", False)
    agent = filled_agent(DQNConfig(batch_size=batch, **kw))
    if relu_copies:
        for module in agent.online.modules():
            if isinstance(module, torch.nn.ReLU):
                module.inplace = False
    return agent


def bench_update(repeats: int, updates: int = 30, batch: int = 8) -> dict[str, Any]:
    agents = {name: _variant_agent(kw, batch) for name, kw in UPDATE_VARIANTS.items()}

    def block(agent: DQNAgent) -> Callable[[], float]:
        return timed_calls(agent.learn, updates)

    for agent in agents.values():  # warm-up: allocator, oneDNN primitive caches
        block(agent)()
    times = interleave({n: block(a) for n, a in agents.items()}, repeats)

    def paired(ref: str, name: str) -> float:  # per repeat, then the median
        pairs = zip(times[ref], times[name], strict=True)
        return round(statistics.median(r / t for r, t in pairs), 3)

    ratio = {n: paired(BEFORE, n) for n in times}
    for name in ("Adam fused", "Adam fused + bf16"):
        ratio[name] = paired("Adam foreach", name)
    return {
        "batch": batch,
        "ms": {n: _median_ms(ts) for n, ts in times.items()},
        "speedup": ratio,
        "speedup_note": f"vs {BEFORE}; Adam fused rows vs Adam foreach (RMSprop has no fused)",
    }


def bench_act(repeats: int, calls: int = 300) -> dict[str, Any]:
    agent = filled_agent(DQNConfig())
    obs = agent.replay.frames[0]
    x = agent._input(obs[None])
    agent.online.eval()

    def act() -> float:
        t0 = time.perf_counter()
        for _ in range(calls):
            agent.act(obs, greedy=True)
        return (time.perf_counter() - t0) / calls

    def forward(mode: Callable[[], Any]) -> Callable[[], float]:
        def run() -> float:
            t0 = time.perf_counter()
            for _ in range(calls):
                with mode():
                    agent.online(x)
            return (time.perf_counter() - t0) / calls

        return run

    times = interleave(
        {
            "act (greedy)": act,
            "forward no_grad": forward(torch.no_grad),
            "forward inference_mode": forward(torch.inference_mode),
        },
        repeats,
    )
    return {"ms": {n: _median_ms(ts) for n, ts in times.items()}}


# -- real training runs ---------------------------------------------------------------------------
def train_steps_per_s(agent_overrides: dict[str, Any], episodes: int, seed: int = 0) -> float:
    """Agent steps/s of a real ``training.loop.train`` run (no videos, one final checkpoint)."""
    from pixelreach.training.config import Config, TrainConfig
    from pixelreach.training.loop import train

    cfg = Config(
        seed=seed,
        device="cpu",
        agent=DQNConfig(**agent_overrides),
        train=TrainConfig(
            episodes=episodes, progress=False, video_episodes=0, checkpoint_every=episodes
        ),
    )
    with tempfile.TemporaryDirectory() as tmp:
        results = train(cfg, Path(tmp), in_sweep=True)
    return results["steps"] / results["wall_seconds"]


def bench_train(repeats: int, episodes: int) -> dict[str, Any]:
    variants = {"defaults": {}, "bf16": {"bf16": True}}
    rates = interleave(
        {n: (lambda kw=kw: train_steps_per_s(kw, episodes)) for n, kw in variants.items()},
        repeats,
    )
    return {
        "episodes_per_run": episodes,
        "steps_per_s": {n: round(statistics.median(r), 1) for n, r in rates.items()},
        "runs_steps_per_s": {n: [round(x, 1) for x in r] for n, r in rates.items()},
    }


def sum_of_parts(report: dict[str, Any]) -> dict[str, Any]:
    """A default training run's steps/s against what its parts cost timed alone: one update, one
    greedy act (an upper bound: exploring steps skip the forward pass) and one env.step."""
    from pixelreach.tools.bench_env import bench_env

    env = bench_env(steps=500, repeats=3, warmup=100)["results"]
    parts = {
        "update_ms": report["update"]["ms"][DEFAULTS],
        "act_ms": report["act"]["ms"]["act (greedy)"],
        "env_step_ms": round(env["step_ms"], 3),
    }
    predicted = 1e3 / sum(parts.values())
    measured = report["train"]["steps_per_s"]["defaults"]
    # The same parts timed inside a bare act/step/learn loop: what they cost interleaved (each
    # evicts the others' caches), apart from what the training loop adds around them.
    env = make_env()
    loop = EnvLoop(DQNAgent(env.observation_space, env.action_space, DQNConfig(), seed=0), env)
    loop.steps(50)
    in_loop = loop.timed_steps(600)
    env.close()
    in_loop_rate = 1e3 / sum(in_loop.values())
    return parts | {
        "predicted_steps_per_s": round(predicted, 1),
        "measured_steps_per_s": measured,
        "measured_over_predicted": round(measured / predicted, 3),
        "in_loop": in_loop,
        "in_loop_steps_per_s": round(in_loop_rate, 1),
        "measured_over_in_loop": round(measured / in_loop_rate, 3),
    }


# -- command line ---------------------------------------------------------------------------------
def run_all(args) -> dict[str, Any]:
    from pixelreach.tools.bench_env import machine_info, now

    before = torch.get_num_threads()
    report: dict[str, Any] = {"benchmark": "learner", "when": now(), "machine": machine_info()}
    try:
        torch.set_num_threads(1)  # the report's setting (train.torch_threads=0 means 1)
        report["update"] = bench_update(args.repeats, args.updates)
        report["act"] = bench_act(args.repeats)
        if args.train_episodes:
            report["train"] = bench_train(max(1, args.repeats // 2), args.train_episodes)
            report["parts"] = sum_of_parts(report)
        if not args.no_sb3:
            report["sb3"] = bench_sb3(args.repeats, args.block_steps)
        if not args.no_lstm:
            report["lstm"] = bench_lstm(args.repeats, max(10, args.block_steps // 3))
    finally:
        torch.set_num_threads(before)
    report["note"] = "medians of interleaved repeats; ratios are medians of per-repeat ratios"
    return report


def print_learner(report: dict[str, Any]) -> None:
    u = report["update"]
    print(f"pixelreach learner benchmark ({report['machine']['cpu_count']} cpus; {report['note']})")
    print(f"  update at batch {u['batch']}, 1 thread:")
    for name, ms in u["ms"].items():
        print(f"    {name:<46}{ms:>9.2f} ms  x{u['speedup'][name]:.2f}")
    print("  act, batch 1:")
    for name, ms in report["act"]["ms"].items():
        print(f"    {name:<46}{ms:>9.3f} ms")
    if "parts" in report:
        p = report["parts"]
        print(
            f"  a default run against its parts: update {p['update_ms']:.2f} + act "
            f"{p['act_ms']:.2f} + env.step {p['env_step_ms']:.2f} ms -> "
            f"{p['predicted_steps_per_s']:.1f} steps/s predicted, {p['measured_steps_per_s']:.1f}"
            f" measured (x{p['measured_over_predicted']:.2f})"
        )
        q = p["in_loop"]
        print(
            f"  the same parts inside a bare loop: update {q['update_ms']:.2f} + act "
            f"{q['act_ms']:.2f} + env.step {q['env_step_ms']:.2f} ms -> "
            f"{p['in_loop_steps_per_s']:.1f} steps/s; the training loop's own cost: "
            f"x{p['measured_over_in_loop']:.2f}"
        )
    sections = [("train", "real training runs, 1 thread"), ("lstm", "LSTM agent on the arm")]
    if "sb3" in report:
        sb3 = report["sb3"]
        title = f"vs SB3 DQN, batch 32, Adam, target net, {sb3['threads']} threads"
        print(f"  {title}, {sb3['env_steps_each']} env steps each:")
        for name, rate in sb3["steps_per_s"].items():
            ratios = ""
            if "speedup_vs_sb3_default" in sb3:
                ratios = (
                    f"  x{sb3['speedup_vs_sb3_default'][name]:.2f} vs SB3 default, "
                    f"x{sb3['speedup_vs_sb3_like_for_like'][name]:.2f} vs SB3 + our net"
                )
            print(f"    {name:<46}{rate:>7.1f} steps/s{ratios}")
    for key, title in sections:
        if key in report:
            print(f"  {title}:")
            for name, rate in report[key]["steps_per_s"].items():
                print(f"    {name:<46}{rate:>7.1f} steps/s")


def add_parser(sub) -> None:
    from pixelreach.tools import args as a

    p = sub.add_parser("learner", help="DQN update/act cost, training steps/s, vs SB3 DQN")
    p.add_argument("--repeats", type=a.REPEATS, default=5, help="interleaved repeats (default 5)")
    p.add_argument("--updates", type=a.UPDATES, default=30, help="updates per timed block")
    p.add_argument("--block-steps", type=a.STEPS, default=150, help="env steps per timed block")
    p.add_argument(
        "--train-episodes",
        type=a.count(10_000_000, low=0),
        default=30,
        help="episodes per real run, 0 skips",
    )
    p.add_argument("--no-sb3", action="store_true", help="skip the Stable-Baselines3 runs")
    p.add_argument("--no-lstm", action="store_true", help="skip the LSTM runs")
    p.add_argument("--out", default="outputs/bench/learner.json", help="JSON file to write")
    p.set_defaults(func=cmd_learner)


def cmd_learner(args) -> int:
    from pixelreach.training.files import write_json

    report = run_all(args)
    print_learner(report)
    print(f"  wrote {write_json(report, args.out)}")
    return 0
