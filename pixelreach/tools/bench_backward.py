"""What the hand-written gradients buy: one SAC or TD3 update with agent.backward=manual against
agent.backward=autograd, side by side in one process.

    pixelreach-bench backward [--repeats 7] [--updates 200] [--obs state|pixels] [--table PATH]

Each agent is built on the torque arm's state spaces (7 numbers in, 2 torques out) at
+experiment=reach_sac's sizes (64-64 networks, batch 128) and at the papers' (256-256, batch
256), with a replay filled by random transitions. ``--obs pixels``: on its 64 x 64 frames at
+experiment=reach_sac_pixels' sizes (3 stacked, shifts of 4, 256-256, batch 32), where only the
MLPs' gradients are by hand and the convolutions' are autograd's either way. A block times
``--updates`` learn() calls, one torch thread; the blocks of all variants are interleaved and
repeated, and each figure is the median over the repeats, so a drift in the machine's load hits
every variant alike.
"""

from __future__ import annotations

import statistics

import numpy as np
import torch

from pixelreach.sac import SACAgent, SACConfig, TD3Agent, TD3Config
from pixelreach.tools.bench_env import interleave, machine_info, now, timed_calls

AGENTS = {"sac": (SACAgent, SACConfig), "td3": (TD3Agent, TD3Config)}
SIZES = {"reach_sac": ((64, 64), 128), "papers": ((256, 256), 256)}  # (hidden, batch)
PIXEL_SIZES = {"reach_sac_pixels": ((256, 256), 32)}
# reach_sac_pixels' pixel fields; a small replay: each row holds two 36 KiB stacks
PIXELS = {"frame_stack": 3, "augment_shift": 4, "feature_dim": 50, "replay_size": 1_000}


def filled(
    kind: str, backward: str, hidden: tuple[int, ...], batch: int, obs: str = "state", seed=0
):
    """An agent of ``kind`` past its random phase, its replay full of random transitions."""
    from pixelreach.env import PixelReachEnv

    env = PixelReachEnv(task="point", control="torque", obs=obs, reward="shaped")
    obs_space, action_space = env.observation_space, env.action_space
    env.close()
    agent_cls, cfg_cls = AGENTS[kind]
    fields = {"replay_size": 10_000} | (PIXELS if obs == "pixels" else {})
    cfg = cfg_cls(
        hidden_sizes=hidden, batch_size=batch, learning_starts=0, backward=backward, **fields
    )
    agent = agent_cls(obs_space, action_space, cfg, seed=seed)
    rng = np.random.default_rng(seed)
    shape, act = agent.obs_shape, action_space.shape  # as stored: stacks from pixels

    def observation() -> np.ndarray:
        if obs == "pixels":
            return rng.integers(0, 256, shape, dtype=np.uint8)
        return rng.standard_normal(shape).astype(np.float32)

    for _ in range(cfg.replay_size):
        if not agent.replay.open:  # each state stored once: an episode ends where one stops
            agent.replay.add_first(observation())
        agent.replay.add(
            rng.uniform(-1, 1, act).astype(np.float32),
            float(rng.standard_normal()),
            observation(),
            bool(rng.random() < 0.05),
            False,
        )
    return agent


def bench_backward(repeats: int = 7, updates: int = 200, obs: str = "state") -> dict:
    torch.set_num_threads(1)
    sizes = PIXEL_SIZES if obs == "pixels" else SIZES
    variants = {
        f"{kind} {size} {backward}": filled(kind, backward, *sizes[size], obs)
        for kind in AGENTS
        for size in sizes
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
            "obs": obs,
            "sizes": {k: {"hidden_sizes": list(h), "batch_size": b} for k, (h, b) in sizes.items()},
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
        print(f"  {stem:<23} manual {manual:8.3f}  autograd {auto:8.3f}  {ratio:.2f}x")


def add_parser(sub) -> None:
    from pixelreach.tools import args as a

    p = sub.add_parser("backward", help="SAC/TD3 update: hand-written gradients vs autograd")
    p.add_argument("--repeats", type=a.REPEATS, default=7, help="interleaved repeats (default 7)")
    p.add_argument("--updates", type=a.UPDATES, default=200, help="updates per timed block")
    p.add_argument(
        "--obs", choices=("state", "pixels"), default="state", help="the agents' observation"
    )
    p.add_argument("--out", default="outputs/bench/backward.json", help="JSON file to write")
    from pixelreach.tools.table_data import add_flag

    add_flag(p, "the report")
    p.set_defaults(func=cmd_backward)


def cmd_backward(args) -> int:
    from pixelreach.training.files import write_json

    report = bench_backward(args.repeats, args.updates, args.obs)
    print_backward(report)
    print(f"  wrote {write_json(report, args.out)}")
    if args.table:
        from pixelreach.tools import table_data

        print(f"  wrote {table_data.write(report, args.table)}")
    return 0
