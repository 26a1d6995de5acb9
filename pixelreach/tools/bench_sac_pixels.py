"""SAC from pixels side by side: four arms on one task, with the same seeds and agent steps.

    pixelreach-bench sac-pixels [--seeds 0 1 2] [--steps 3000] [--preset reach_sac_pixels]
                                [--table PATH] [-- train.py overrides]

The arms:

- ``state``: our SAC from the state, with the preset's networks, batch and schedule;
- ``pixels``: our SAC from the preset's frames (encoder, stack, shift);
- ``pixels, no shift``: the same with ``agent.augment_shift=0``;
- ``SB3 CnnPolicy``: Stable-Baselines3's SAC with ``CnnPolicy`` on the same env, frames
  stacked by its VecFrameStack, with the same batch, hidden widths, feature width, learning
  rate, gamma, tau, replay, random phase and update rate (its NatureCNN trunk costs about what
  ours does: 5.9 against 6.0 million multiply-adds per 64 x 64 x 9 stack).

Each arm trains for ``--steps`` agent steps on one torch thread, in one process, one arm after
another per seed (so a change in the machine's load hits all four). Figures per arm: agent
steps per second of wall clock and per CPU second, the seconds spent in env.step (physics and
render), in act (the encoder's forward when acting) and in learn (the updates; SB3's time
outside env.step), and the held-out reach rate of the final greedy policy on the preset's
train.eval_seed placements (train.eval_episodes of them). Needs ``pip install -e .[sb3]``.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

from pixelreach.tools.peers import Outcomes, StackedSB3, sb3_settings
from pixelreach.training.config import Config, env_kwargs

ARMS = {  # our arms: overrides on top of the preset
    "state": ["env.obs=state", "agent.frame_stack=1", "agent.augment_shift=0"],
    "pixels": [],
    "pixels, no shift": ["agent.augment_shift=0"],
}
SB3 = "SB3 CnnPolicy"
# summarised per arm and rendered in this order
FIGURES = ("wall_seconds", "steps_per_second", "steps_per_cpu_second", "eval_reach_rate")
TARGET_SPEEDUP = 2.0  # our pixel SAC over SB3's CnnPolicy SAC, in agent steps per second


def compose(preset: str, overrides: list[str]) -> Config:
    from pixelreach.cli.checks import config_of

    return config_of([f"+experiment={preset}", *overrides])


def heldout(cfg: Config, agent) -> float:
    from pixelreach.env import PixelReachEnv
    from pixelreach.training.heldout import reach_rate

    seed = cfg.train.eval_seed
    with PixelReachEnv(**env_kwargs(cfg)) as env:
        placements = env.evaluation_placements(cfg.train.eval_episodes, seed)
        return reach_rate(env, agent, placements, seed)


def run_ours(cfg: Config, steps: int) -> dict:
    """``steps`` agent steps of the training loop's order (act, step, observe, learn)."""
    from pixelreach.env import PixelReachEnv
    from pixelreach.training.agents import make_agent

    env = Outcomes(PixelReachEnv(**env_kwargs(cfg)))
    agent = make_agent(cfg.agent, env, "cpu", cfg.seed)
    acting = learning = 0.0
    t0, cpu = time.perf_counter(), time.process_time()
    obs, _ = env.reset(seed=cfg.seed)
    agent.begin_episode(obs)
    for _ in range(steps):
        t = time.perf_counter()
        action = agent.act(obs)
        acting += time.perf_counter() - t
        obs, reward, terminated, truncated, _ = env.step(action)
        agent.observe(action, reward, obs, terminated, truncated)
        t = time.perf_counter()
        agent.learn()
        learning += time.perf_counter() - t
        if terminated or truncated:
            obs, _ = env.reset()
            agent.begin_episode(obs)
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu
    env.close()
    return figures(steps, wall, cpu, env, acting, learning) | {
        "eval_reach_rate": heldout(cfg, agent)
    }


def run_sb3(cfg: Config, steps: int) -> dict:
    from stable_baselines3 import SAC
    from stable_baselines3.common.vec_env import DummyVecEnv, VecFrameStack

    from pixelreach.env import PixelReachEnv

    a = cfg.agent
    env = Outcomes(PixelReachEnv(**env_kwargs(cfg)))
    venv = VecFrameStack(DummyVecEnv([lambda: env]), a.frame_stack, channels_order="last")
    settings = sb3_settings(a)
    settings["policy_kwargs"]["features_extractor_kwargs"] = {"features_dim": a.feature_dim}
    model = SAC("CnnPolicy", venv, **settings, seed=cfg.seed)
    t0, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=steps, progress_bar=False)
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu
    venv.close()
    out = figures(steps, wall, cpu, env, None, wall - env.seconds)
    return out | {"eval_reach_rate": heldout(cfg, StackedSB3(model, a.frame_stack))}


def figures(steps, wall, cpu, env: Outcomes, acting, learning) -> dict:
    return {
        "steps": steps,
        "episodes": len(env.outcomes),
        "wall_seconds": wall,
        "steps_per_second": steps / wall,
        "steps_per_cpu_second": steps / cpu,
        "env_seconds": env.seconds,
        "act_seconds": acting,
        "learn_seconds": learning,
        "wins": env.outcomes.count("win"),
    }


def arm_configs(preset: str, overrides: list[str]) -> dict[str, Config]:
    """Each of our arms' config (checks.Refused, one line, if one is bad)."""
    return {arm: compose(preset, [*overrides, *extra]) for arm, extra in ARMS.items()}


def bench_sac_pixels(
    seeds: list[int],
    steps: int,
    preset: str,
    overrides: list[str],
    base: dict[str, Config] | None = None,
) -> dict:
    """The four arms on each seed; ``base`` is arm_configs(preset, overrides), composed here
    when not given."""
    import torch

    from pixelreach.training import heap

    torch.set_num_threads(1)
    base = base or arm_configs(preset, overrides)
    # process-wide, as in training (train.keep_heap): every arm, SB3's included, runs under it
    kept = base["pixels"].train.keep_heap and heap.keep_freed_memory()
    runs = []
    started = time.perf_counter()
    for seed in seeds:
        row = {"seed": seed}
        for arm, cfg in base.items():
            row[arm] = run_ours(replace(cfg, seed=seed), steps)
            print(f"  seed {seed} {arm}: {summary_line(row[arm])}", flush=True)
        row[SB3] = run_sb3(replace(base["pixels"], seed=seed), steps)
        print(f"  seed {seed} {SB3}: {summary_line(row[SB3])}", flush=True)
        runs.append(row)
    arms = [*ARMS, SB3]
    spread = {
        arm: {
            k: [min(v), statistics.median(v), max(v)]
            for k in FIGURES
            if (v := [r[arm][k] for r in runs])
        }
        for arm in arms
    }
    speedups = [r["pixels"]["steps_per_second"] / r[SB3]["steps_per_second"] for r in runs]
    a = base["pixels"].agent
    return {
        "benchmark": "sac-pixels",
        "settings": {
            "preset": preset,
            "overrides": overrides,
            "steps": steps,
            "seeds": seeds,
            "batch_size": a.batch_size,
            "hidden_sizes": list(a.hidden_sizes),
            "feature_dim": a.feature_dim,
            "frame_stack": a.frame_stack,
            "augment_shift": a.augment_shift,
            "learning_starts": a.learning_starts,
            "eval_episodes": base["pixels"].train.eval_episodes,
            "torch_threads": 1,
            "keep_heap": kept,
        },
        "total_wall_seconds": round(time.perf_counter() - started, 1),
        "summary": {
            "arms": spread,
            "speedups": speedups,
            "speedup_median": statistics.median(speedups),
            "pass": {f"speedup >= {TARGET_SPEEDUP}": statistics.median(speedups) >= TARGET_SPEEDUP},
        },
        "runs": runs,
    }


def summary_line(r: dict) -> str:
    return (
        f"{r['steps_per_second']:.1f} steps/s ({r['env_seconds']:.0f} s env, "
        f"{r['learn_seconds']:.0f} s learn), held-out {r['eval_reach_rate']:.2f}"
    )


def docs_table(report: dict, table: str = "PATH") -> dict:
    """One row per arm: medians over the seeds with their ranges, and where the time went."""
    from pixelreach.tools.table_data import rows_table

    runs, arms = report["runs"], report["summary"]["arms"]
    rows = []
    for arm, s in arms.items():
        share = [
            sum(r[arm][k] for r in runs) / sum(r[arm]["wall_seconds"] for r in runs)
            for k in ("env_seconds", "learn_seconds")
        ]
        low_mid_high = (s[k] for k in FIGURES)
        rows.append([arm, *([mid, low, high] for low, mid, high in low_mid_high), *share])
    st = report["settings"]
    spread = {"format": "{:.1f} ({:.1f}–{:.1f})"}
    return rows_table(
        [
            "arm",
            {"title": "training wall s, median (range)", "format": "{:.0f} ({:.0f}–{:.0f})"},
            {"title": "agent steps/s", **spread},
            {"title": "per CPU second", **spread},
            {"title": "held-out reach", "format": "{:.2f} ({:.2f}–{:.2f})"},
            {"title": "share in env.step", "format": "{:.0%}"},
            {"title": "share in learning", "format": "{:.0%}"},
        ],
        rows,
        source=f"pixelreach-bench sac-pixels --seeds {' '.join(map(str, st['seeds']))} "
        f"--steps {st['steps']} --preset {st['preset']} --table {table}",
        note=f"{st['steps']:,} agent steps per arm and seed, {len(st['seeds'])} seeds, one torch "
        f"thread, {heap_words(st.get('keep_heap'))}; speedup of pixels over SB3 CnnPolicy, median "
        f"{report['summary']['speedup_median']:.2f}×",
        machine=report.get("machine", {}).get("cpu", "not recorded"),
        when=report.get("when", "not recorded"),
    )


def heap_words(kept: bool | None) -> str:
    """How the run's malloc treated freed memory (train.keep_heap), for the table's note."""
    return {True: "freed memory kept", False: "the system's malloc defaults"}.get(
        kept, "malloc settings not recorded"
    )


def add_parser(sub) -> None:
    from pixelreach.tools import args as a

    p = sub.add_parser("sac-pixels", help="SAC from pixels: 4 arms with SB3's CnnPolicy SAC")
    p.add_argument("--seeds", type=a.SEED, nargs="+", default=[0, 1, 2])
    p.add_argument("--steps", type=a.STEPS, default=3000, help="agent steps per arm and seed")
    p.add_argument("--preset", default="reach_sac_pixels", help="the +experiment to run")
    p.add_argument("--out", default="outputs/bench/sac-pixels.json", help="JSON file to write")
    from pixelreach.tools.table_data import add_flag

    add_flag(p, "a row per arm")
    p.add_argument("overrides", nargs="*", help="train.py overrides after the preset")
    p.set_defaults(func=cmd_sac_pixels)


def cmd_sac_pixels(args) -> int:
    from pixelreach.cli.checks import Refused, refuse
    from pixelreach.tools.bench_env import machine_info, now
    from pixelreach.training.files import write_json

    try:
        base = arm_configs(args.preset, args.overrides)
    except Refused as err:
        refuse(err)
    report = bench_sac_pixels(args.seeds, args.steps, args.preset, args.overrides, base)
    report |= {"when": now(), "machine": machine_info()}
    s = report["summary"]
    print(f"SAC from pixels, side by side ({report['total_wall_seconds']} s)")
    for arm, figures_ in s["arms"].items():
        print(f"  {arm:<18} {figures_}")
    print(f"  speedup over SB3 {s['speedup_median']:.2f}x (target >= {TARGET_SPEEDUP}x)")
    print(f"  wrote {write_json(report, args.out)}")
    if args.table:
        from pixelreach.tools import table_data

        print(f"  wrote {table_data.write(docs_table(report, args.table), args.table)}")
    return 0
