"""Greedy evaluation of a trained run, on the clean arm or a perturbed "real" one (the sim gap).

``python evaluate.py checkpoint=<run dir or checkpoint.pt> episodes=100 sim_gap=true`` composes
conf/evaluate.yaml onto ``EvalConfig`` and calls ``cli``; results go to the run directory as
eval_clean.json or eval_<preset>.json.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

from pixelreach import checks
from pixelreach.cli import resume
from pixelreach.env import PixelReachEnv, simgap
from pixelreach.env.registry import CONTROLS
from pixelreach.env.rewards import OUTCOMES
from pixelreach.training import agents, startup
from pixelreach.training import checkpoint as ckpt
from pixelreach.training.config import SEED_MAX, Config, called_as, env_kwargs
from pixelreach.training.episodes import play_greedy
from pixelreach.training.eval_output import print_results, write_videos
from pixelreach.training.files import write_json
from pixelreach.training.loop import pick_device

VIDEO_EPISODES = 3  # episodes recorded with video=true
RENDERS = ("none", "human")


@dataclass
class EvalConfig:
    checkpoint: str = MISSING
    """A run directory or its checkpoint.pt."""
    episodes: int | None = None
    """Greedy episodes to run, at most 1,000,000; unset: 100, or every placement of a placement
    set (with one, at most that many: its first ones)."""
    seed: int = 0
    """Env seed of the first episode; episode k is reset with seed + k, the last at most
    SEED_MAX = 2^32 - 1 ("played": the episodes) (placements=heldout:
    the run's train.eval_seed, as its evaluations were)."""
    placements: str = "none"
    """"none" (episode k reset with seed + k), "heldout" (the run's held-out set, played as
    training played it: its train.eval_episodes placements, the seed ignored) or a JSON
    file of reset-options dicts, each checked by the run's task: the keys it reads, finite
    numbers within the arm's reach."""
    sim_gap: Any = False
    """false (clean arm) | true (the default preset) | a preset: none, mild, default, harsh."""
    epsilon: float = 0.0
    """Probability of a uniformly random action per step, in [0, 1] (0 = greedy; DQN's Atari
    evaluations used 0.05): does the policy fail for want of a nudge, in loops or stuck poses?"""
    video: bool = False
    """Write an mp4 of the first episodes' frames, and the same frames to TensorBoard (eval/)."""
    render: str = "none"
    """"none" or "human" (watch in the pybullet GUI; needs a display)."""
    device: str = "cpu"
    """"cpu", "cuda" or "auto"."""

    def validate(self) -> EvalConfig:
        """Every argument within its bound, as train's keys are (checks.ConfigError)."""
        checks.require(
            "checkpoint",
            self.checkpoint,
            isinstance(self.checkpoint, str) and self.checkpoint.strip() != "",
            "must name a run directory or its checkpoint.pt",
        )
        if self.episodes is not None:
            checks.integer("episodes", self.episodes, 1, MAX_EPISODES)
        played = DEFAULT_EPISODES if self.episodes is None else self.episodes
        checks.integer("seed", self.seed, 0, SEED_MAX + 1 - played)  # episode k: seed + k
        checks.require(
            "placements",
            self.placements,
            isinstance(self.placements, str) and self.placements.strip() != "",
            'must be "none", "heldout" or a JSON file of reset-options dicts',
        )
        gaps = (False, True, "false", "true", *simgap.PRESETS)
        ok = isinstance(self.sim_gap, (bool, str)) and self.sim_gap in gaps
        checks.require(
            "sim_gap",
            self.sim_gap,
            ok,
            f"must be false, true or a preset: {', '.join(simgap.PRESETS)}",
        )
        checks.within("epsilon", self.epsilon, 0.0, 1.0)
        checks.choice("render", self.render, RENDERS)
        checks.choice("device", self.device, ("auto", "cpu", "cuda"))
        return self


DEFAULT_EPISODES = 100  # episodes=null without placements
MAX_EPISODES = 1_000_000  # each a greedy episode, its figures kept in the JSON


class EvalError(Exception):
    """A bad argument or checkpoint: printed as one line, exit status 2."""


def register() -> None:
    ConfigStore.instance().store(name="evaluate_schema", node=EvalConfig)
    if not OmegaConf.has_resolver("called_as"):  # its --help names the command as called
        OmegaConf.register_new_resolver("called_as", called_as)


def cli(cfg: DictConfig) -> dict:
    """What evaluate.py runs inside Hydra: any failure of the arguments is one line and exit 2."""
    try:
        if OmegaConf.is_missing(cfg, "checkpoint"):
            raise EvalError("checkpoint=<run dir or checkpoint.pt> is required")
        args: EvalConfig = OmegaConf.to_object(cfg)
        startup.raise_at_once()
        results = evaluate(args)
    except EvalError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    print_results(results)
    return results


def check(args: EvalConfig) -> str | None:
    """The sim-gap preset (None = clean), after checking every argument."""
    try:
        args.validate()
    except checks.ConfigError as err:
        raise EvalError(str(err)) from None
    gap = simgap.resolve(args.sim_gap)
    return None if gap == "none" else gap


def load(location: str) -> tuple[Path, dict, Config]:
    """(run dir, bundle, config) of a checkpoint; EvalError naming the path otherwise."""
    try:
        path = ckpt.resolve(location)
        bundle = ckpt.load(path)
        if resume.is_held_elsewhere(path.parent):  # its checkpoint.pt is replaced as it trains
            raise ValueError(
                "its run is still going (another process holds its run.lock): evaluate it "
                "once it stops, or a copy of its checkpoint.pt"
            )
        cfg = Config.from_dict(bundle["config"])
    except (FileNotFoundError, ValueError) as err:
        raise EvalError(f"checkpoint={location}: {err}") from None
    except Exception as err:  # a config this version cannot rebuild
        raise EvalError(f"checkpoint={location}: cannot read it ({type(err).__name__})") from None
    bad = agents.unsound(bundle)
    if bad:  # a run stopped on a NaN loss: its greedy policy would be argmax over NaN
        raise EvalError(f"checkpoint={location}: its agent state holds NaN or inf ({bad[0]})")
    # Another run's file dropped into this dir: its scores would be written as this run's.
    foreign = resume.not_this_runs(cfg, path)
    if foreign:
        raise EvalError(f"checkpoint={location}: {foreign}")
    return path.parent, bundle, cfg


def check_writable(run_dir: Path) -> None:
    """Results go beside the checkpoint: find out before playing the episodes, not after."""
    try:
        with tempfile.NamedTemporaryFile(dir=run_dir, prefix=".write-test-"):
            pass
    except OSError as err:
        raise EvalError(
            f"checkpoint={run_dir}: cannot write the results there ({err.strerror or err})"
        ) from None


def evaluate(args: EvalConfig) -> dict:
    gap = check(args)
    try:
        device = pick_device(args.device)
    except ValueError as err:
        raise EvalError(str(err)) from None
    run_dir, bundle, cfg = load(args.checkpoint)
    check_writable(run_dir)
    if args.epsilon and CONTROLS[cfg.env.control].actions != "discrete":
        raise EvalError(
            f"epsilon={args.epsilon} needs discrete actions, not env.control={cfg.env.control}"
        )
    kwargs = env_kwargs(cfg) | {"sim_gap": gap, "domain_randomization": False}
    # A state observation is no picture: its videos show the env's rendered view instead.
    mode = "rgb_array" if args.video and cfg.env.obs == "state" else None
    try:
        env = PixelReachEnv(**kwargs, render_mode="human" if args.render == "human" else mode)
    except RuntimeError as err:  # the GUI without a display
        raise EvalError(f"render={args.render}: {err}") from None
    t0 = time.perf_counter()
    try:
        agent = agents.restore(bundle, cfg.agent, env, device, cfg.seed)
        torch.set_num_threads(1)  # one 64x64 frame at a time: more threads only cost
        placements = placements_of(args, env, cfg)
        seed = cfg.train.eval_seed if args.placements == "heldout" else args.seed
        episodes, frames = run_episodes(
            env, agent, args, VIDEO_EPISODES if args.video else 0, placements, seed
        )
    finally:
        env.close()
    tag = gap or "clean"
    if args.placements != "none":  # eval_clean_heldout.json, eval_mild_<file>.json, ...
        tag += "_" + ("heldout" if args.placements == "heldout" else Path(args.placements).stem)
    if args.epsilon:  # eval_clean_heldout_epsilon0.05.json beside the greedy one
        tag += f"_epsilon{args.epsilon:g}"
    results = summarize(episodes) | {
        "sim_gap": gap or "none",
        "sim_gap_values": simgap.PRESETS[gap or "none"].to_dict(),
        "checkpoint": str(run_dir / ckpt.FILENAME),
        "episodes": len(episodes),
        "placements": args.placements,
        "epsilon": args.epsilon,
        "seed": seed,
        "trained_episodes": bundle["progress"]["episode"],
        "trained_with": {
            k: getattr(cfg.env, k)
            for k in ("objective", "reward", "control", "sim_gap", "domain_randomization")
        },
        "wall_seconds": round(time.perf_counter() - t0, 3),
    }
    # Played: a signal is only recorded from here, so no video lands without its json.
    startup.install()
    if frames:
        results["videos"] = write_videos(frames, run_dir, tag, results, agent.updates)
    results["per_episode"] = episodes
    results["json"] = str(run_dir / f"eval_{tag}.json")
    write_json(results, Path(results["json"]))
    return results


def placements_of(args: EvalConfig, env: PixelReachEnv, cfg: Config) -> list[dict | None]:
    """Reset options per episode: None (seeded resets), the held-out set, or a file's."""
    if args.placements == "none":
        return [None] * (DEFAULT_EPISODES if args.episodes is None else args.episodes)
    if args.placements == "heldout":
        chosen = env.evaluation_placements(cfg.train.eval_episodes, cfg.train.eval_seed)
    else:
        try:
            chosen = json.loads(Path(args.placements).read_text())
        except (OSError, ValueError) as err:
            raise EvalError(f"placements={args.placements}: {err}") from None
        ok = isinstance(chosen, list) and chosen and all(isinstance(p, dict) for p in chosen)
        if not ok:
            why = "must hold a list of reset-options dicts"
            raise EvalError(f"placements={args.placements}: {why}")
        for i, options in enumerate(chosen):  # every one before any is played
            try:
                env.task.check_placement(options, f"[{i}].")
            except checks.ConfigError as err:
                raise EvalError(f"placements={args.placements}: {err}") from None
    if args.episodes is not None and args.episodes > len(chosen):
        raise EvalError(
            f"episodes={args.episodes} exceeds the {len(chosen)} placements of "
            f"placements={args.placements}: leave episodes unset to play each once"
        )
    return chosen if args.episodes is None else chosen[: args.episodes]


def run_episodes(
    env: PixelReachEnv, agent, args: EvalConfig, record: int, placements: list, first_seed: int
) -> tuple[list[dict], list[tuple[list[np.ndarray], str]]]:
    """Per-episode figures (with each one's seed and placement), and the frames (or, for state
    observations, views) of the first ``record`` episodes."""
    episodes, frames = [], []
    views = env.render_mode == "rgb_array"
    realtime = env.cfg.step_seconds if args.render == "human" else 0.0
    for k, options in enumerate(placements):
        seed = first_seed + k  # with placements too: what they leave open (noise) repeats
        keep = k < record
        played = play_greedy(
            env,
            agent,
            seed=seed,
            options=options,
            frames=keep and not views,
            views=keep and views,
            realtime=realtime,
            epsilon=args.epsilon,
        )
        episodes.append({"seed": seed, "placement": options, **played.figures()})
        if keep:
            frames.append((played.views if views else played.frames, played.outcome))
    return episodes, frames


def summarize(episodes: list[dict]) -> dict:
    counts = Counter(e["outcome"] for e in episodes)
    return {
        "reach_rate": counts["win"] / len(episodes),
        "mean_final_distance": float(np.mean([e["final_distance"] for e in episodes])),
        "max_tip_speed": float(max(e["max_tip_speed"] for e in episodes)),
        "mean_max_tip_speed": float(np.mean([e["max_tip_speed"] for e in episodes])),
        "mean_episode_length": float(np.mean([e["length"] for e in episodes])),
        "mean_return": float(np.mean([e["return"] for e in episodes])),
        "outcomes": {o: counts.get(o, 0) for o in OUTCOMES},
    }
