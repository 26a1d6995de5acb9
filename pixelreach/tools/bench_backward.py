"""What the hand-written gradients buy: one SAC or TD3 update with agent.backward=manual against
agent.backward=autograd, side by side in one process.

    pixelreach-bench backward [--repeats 7] [--updates 200] [--docs]

Each agent is built on the torque arm's state spaces (7 numbers in, 2 torques out) at
+experiment=reach_sac's sizes (64-64 networks, batch 128) and at the papers' (256-256, batch
256), with a replay filled by random transitions. A block times ``--updates`` learn() calls,
one torch thread; the blocks of all variants are interleaved and repeated, and each figure is
the median over the repeats, so a drift in the machine's load hits every variant alike.
"""

from __future__ import annotations

import statistics

import numpy as np
import torch

from pixelreach.sac import SACAgent, SACConfig, TD3Agent, TD3Config
from pixelreach.tools.bench_env import interleave, machine_info, now, timed_calls

AGENTS = {"sac": (SACAgent, SACConfig), "td3": (TD3Agent, TD3Config)}
SIZES = {"reach_sac": ((64, 64), 128), "papers": ((256, 256), 256)}  # (hidden, batch)


def filled(kind: str, backward: str, hidden: tuple[int, ...], batch: int, seed: int = 0):
    """An agent of ``kind`` past its random phase, its replay full of random transitions."""
    from pixelreach.env import PixelReachEnv

    env = PixelReachEnv(task="point", control="torque", obs="state", reward="shaped")
    obs_space, action_space = env.observation_space, env.action_space
    env.close()
    agent_cls, cfg_cls = AGENTS[kind]
    cfg = cfg_cls(
        hidden_sizes=hidden, batch_size=batch, learning_starts=0, replay_size=10_000,
        backward=backward,
    )  # fmt: skip
    agent = agent_cls(obs_space, action_space, cfg, seed=seed)
    rng = np.random.default_rng(seed)
    shape, act = obs_space.shape, action_space.shape
    for _ in range(cfg.replay_size):
        if not agent.replay.open:  # each state stored once: an episode ends where one stops
            agent.replay.add_first(rng.standard_normal(shape).astype(np.float32))
        agent.replay.add(
            rng.uniform(-1, 1, act).astype(np.float32),
            float(rng.standard_normal()),
            rng.standard_normal(shape).astype(np.float32),
            bool(rng.random() < 0.05),
            False,
        )
    return agent


def bench_backward(repeats: int = 7, updates: int = 200) -> dict:
    torch.set_num_threads(1)
    variants = {
        f"{kind} {size} {backward}": filled(kind, backward, *SIZES[size])
        for kind in AGENTS
        for size in SIZES
        for backward in ("manual", "autograd")
    }

    for agent in variants.values():  # warm-up: first calls allocate
        agent.learn()
    blocks = {name: timed_calls(agent.learn, updates) for name, agent in variants.items()}
    times = interleave(blocks, repeats)
    ms = {name: round(statistics.median(t) * 1e3, 4) for name, t in times.items()}
    ratios = {}
    for name in ms:
        if name.endswith(" manual"):
            stem = name.removesuffix(" manual")
            paired = [a / m for a, m in zip(times[f"{stem} autograd"], times[name], strict=True)]
            ratios[stem] = round(statistics.median(paired), 3)
    return {
        "benchmark": "backward",
        "when": now(),
        "config": {
            "repeats": repeats,
            "updates_per_block": updates,
            "sizes": {k: {"hidden_sizes": list(h), "batch_size": b} for k, (h, b) in SIZES.items()},
            "torch_threads": 1,
            "statistic": "median ms per update over repeats; speedup: median of paired ratios",
        },
        "ms_per_update": ms,
        "manual_speedup": ratios,
        "machine": machine_info(),
    }


def print_backward(report: dict) -> None:
    print("pixelreach backward benchmark: ms per update (median), autograd / manual")
    for stem, ratio in report["manual_speedup"].items():
        manual, auto = (report["ms_per_update"][f"{stem} {b}"] for b in ("manual", "autograd"))
        print(f"  {stem:<16} manual {manual:8.3f}  autograd {auto:8.3f}  {ratio:.2f}x")


def add_parser(sub) -> None:
    p = sub.add_parser("backward", help="SAC/TD3 update: hand-written gradients vs autograd")
    p.add_argument("--repeats", type=int, default=7, help="interleaved repeats (default 7)")
    p.add_argument("--updates", type=int, default=200, help="updates per timed block")
    p.add_argument("--out", default="outputs/bench/backward.json", help="JSON file to write")
    p.add_argument(
        "--docs", action="store_true", help="also write docs/data/backward.json and its tables"
    )
    p.set_defaults(func=cmd_backward)


def cmd_backward(args) -> int:
    from pixelreach.training.files import write_json

    report = bench_backward(args.repeats, args.updates)
    print_backward(report)
    print(f"  wrote {write_json(report, args.out)}")
    if args.docs:
        from pixelreach.tools import tables

        print(f"  wrote {tables.save('backward', report)} and re-rendered its tables")
    return 0
