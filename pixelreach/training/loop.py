"""The training loop: one env, one agent (DQN, SAC or TD3, training/agents.py), its learn() after
every agent step."""

from __future__ import annotations

import math
import random
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from pixelreach.agent import UpdatesStopped
from pixelreach.env import PixelReachEnv
from pixelreach.training import checkpoint, diverged, heap
from pixelreach.training.agents import make_agent
from pixelreach.training.config import Config, env_kwargs, train_settings
from pixelreach.training.files import remove_orphans
from pixelreach.training.finish import finish
from pixelreach.training.heldout import HeldOut
from pixelreach.training.metrics import Tally, window_name
from pixelreach.training.progress import Episode, Progress
from pixelreach.training.runlog import RunLog
from pixelreach.training.stop import Interrupted, StopFlag

__all__ = ["Interrupted", "NonFiniteError", "StopFlag", "train"]


class NonFiniteError(RuntimeError):
    """The loss or a Q value became NaN or infinite."""


def pick_device(name: str) -> str:
    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if name == "cuda" and not torch.cuda.is_available():
        raise ValueError("device=cuda but torch sees no CUDA device")
    return name


class Clock:
    """Training wall time, carried across resumes."""

    def __init__(self, before: float = 0.0):
        self.before, self.t0 = before, time.perf_counter()

    def total(self) -> float:
        return self.before + time.perf_counter() - self.t0


def train(
    cfg: Config, run_dir: Path, in_sweep: bool = False, named: frozenset[str] | None = None
) -> dict:
    """Train (or resume, with cfg.train.resume) one run; its results.json figures. A resume
    keeps the run's own config, but for the device and the train.* keys in ``named`` (all of
    cfg.train when None)."""
    cfg, bundle = resumed(cfg, named)
    run = Run(cfg, run_dir, bundle, quiet=in_sweep)
    failed = True
    try:
        with StopFlag() as stop:
            run.agent.stop_requested = lambda: stop.raised
            while run.prog.episode < cfg.train.episodes and not run.out_of_time():
                try:
                    run.step()
                except UpdatesStopped as err:  # partway through a step: nothing to save
                    raise Interrupted(
                        f"interrupted during the updates of agent step {run.prog.steps + 1} "
                        f"({err}); {kept(run_dir, run.saved_at)}"
                    ) from None
                if stop.raised:
                    raise Interrupted(
                        f"interrupted at episode {run.prog.episode}, step {run.prog.steps}; "
                        f"resume with train.resume={run.save().parent}"
                    )
        run.save()
        with StopFlag() as stop:
            results = finish(cfg, run_dir, run.prog, run.agent, run.log, stop)
        failed = False
        return results
    finally:
        run.close(quiet=failed)  # a failing run's error is the one to report, not a close's


def resumed(cfg: Config, named: frozenset[str] | None) -> tuple[Config, dict | None]:
    """The config to run and, for train.resume, the checkpoint bundle to continue from."""
    if not cfg.train.resume:
        return cfg, None
    try:
        bundle = checkpoint.load(cfg.train.resume)
    except checkpoint.CheckpointError as err:
        raise checkpoint.CheckpointError(f"train.resume={cfg.train.resume}: {err}") from None
    saved = Config.from_dict(bundle["config"])
    settings = train_settings(saved.train, cfg.train, named)
    return replace(saved, train=settings, device=cfg.device), bundle


class Run:
    """One run's parts (env, agent, progress, held-out evaluation, logs) and its agent step."""

    def __init__(self, cfg: Config, run_dir: Path, bundle: dict | None, quiet: bool = False):
        self.cfg, self.run_dir = cfg, run_dir
        torch.set_num_threads(cfg.train.torch_threads or 1)
        if cfg.train.keep_heap:
            heap.keep_freed_memory()
        device = pick_device(cfg.device)
        random.seed(cfg.seed)
        np.random.seed(cfg.seed)
        torch.manual_seed(cfg.seed)
        self.env = env = PixelReachEnv(**env_kwargs(cfg))
        self.agent = make_agent(cfg.agent, env, device, cfg.seed)
        self.prog = Progress(tally=Tally(win_reward=cfg.env.reward_k))
        self.heldout = HeldOut(env_kwargs(cfg), env, cfg.train) if cfg.train.eval_every else None
        if cfg.train.curriculum:
            env.set_difficulty(cfg.train.curriculum_start)  # a resume restores its own level
        self.obs = None
        self.saved_at = None  # the episode of the last good checkpoint
        if bundle is not None:
            remove_orphans(run_dir)  # a video or checkpoint half-written when it was killed
            self.agent.load_state_dict(bundle["agent"])
            self.prog = Progress.from_dict(bundle["progress"])
            self.obs = env.set_state(bundle["env"])
            checkpoint.restore_rng(bundle["rng"])
            self.saved_at = self.prog.episode
        prog = self.prog
        self.clock = Clock(prog.wall_seconds)
        self.log = RunLog(run_dir, resumed_at=(prog.episode, prog.steps) if bundle else None)
        self.log.hyperparameters(flat_config(cfg))
        shown = cfg.train.progress and not quiet
        self.lines = shown and not sys.stderr.isatty()  # a log file: a line per checkpoint
        self.bar = tqdm(
            total=cfg.train.episodes,
            initial=prog.episode,
            unit="ep",
            dynamic_ncols=True,
            disable=not shown or self.lines,
        )

    def out_of_time(self) -> bool:
        """At an episode's end (the first one's at the earliest), past train.max_minutes."""
        limit, prog = self.cfg.train.max_minutes, self.prog
        if limit is None or prog.in_episode or prog.episode == 0:
            return False
        return self.clock.total() >= limit * 60

    def step(self) -> None:
        """One agent step: act, env step, store, learn; and the episode's end when it ends."""
        env, agent, prog = self.env, self.agent, self.prog
        if not prog.in_episode:
            self.obs, _ = env.reset(seed=self.cfg.seed if prog.episode == 0 else None)
            agent.begin_episode(self.obs)
            prog.in_episode, prog.current = True, Episode()
        action = agent.act(self.obs)
        self.obs, reward, terminated, truncated, info = env.step(action)
        agent.observe(action, reward, self.obs, terminated, truncated)
        update = agent.learn()
        prog.steps += 1
        prog.current.add(reward, info, update)
        if update and not all(map(math.isfinite, update.values())):
            # Not saved: the update already wrote NaN into the networks.
            raise NonFiniteError(
                f"non-finite loss or Q value at agent step {prog.steps} ({update}); "
                f"{kept(self.run_dir, self.saved_at)}; {diverged.advice(self.cfg, reward)}"
            )
        if terminated or truncated:
            self.episode_ended(info, reward)

    def episode_ended(self, info: dict, reward: float) -> None:
        """Log the episode; held-out evaluation and checkpoint when due."""
        prog, agent = self.prog, self.agent
        stats = prog.end_episode(info, reward, agent.exploration)
        end_episode(prog, stats, self.log, self.bar)
        if self.heldout is not None and self.heldout.due(prog.episode):
            figures = self.heldout.evaluate(agent, prog.episode, prog.evals, self.clock.total())
            self.log.evaluation(prog.episode, figures, prog.steps)
        if prog.episode % self.cfg.train.checkpoint_every == 0:
            self.save()
            if self.lines:
                accuracy = prog.tally.summary()["accuracy_last100"]
                print(
                    f"episode {prog.episode}/{self.cfg.train.episodes}: "
                    f"{window_name('accuracy_last100', prog.episode)} "
                    f"{accuracy:.2f}, exploration {stats['exploration']:.3f}, steps {prog.steps}",
                    flush=True,
                )

    def save(self) -> Path:
        """The whole run as a data-only checkpoint, written atomically; never one whose agent
        state is not finite, which would replace the last good one."""
        state = self.agent.state_dict()
        bad = checkpoint.non_finite(type(self.agent).checked_tensors(state))
        if bad:
            raise NonFiniteError(
                f"the agent state holds NaN or inf ({bad[0]}) at agent step {self.prog.steps}, "
                f"not saved; {kept(self.run_dir, self.saved_at)}"
            )
        self.saved_at = self.prog.episode
        self.prog.wall_seconds = self.clock.total()
        bundle = {
            "agent": state,
            "env": self.env.get_state(),
            "progress": self.prog.to_dict(),
            "rng": checkpoint.rng_states(),
            "config": asdict(self.cfg),
        }
        return checkpoint.save(bundle, self.run_dir / checkpoint.FILENAME)

    def close(self, quiet: bool = False) -> None:
        """Close every part, each even if one before it fails to write (a full disk flushing the
        events); the first such error is raised after, unless ``quiet``."""
        first = None
        parts = (self.bar, self.log, self.env, self.heldout)
        for part in (p for p in parts if p is not None):
            try:
                part.close()
            except OSError as err:
                first = first or err
        if first is not None and not quiet:
            raise first


def kept(run_dir: Path, episode: int | None) -> str:
    """What a diverged run leaves to resume from: its last checkpoint, written before."""
    if episode is None:
        return "no checkpoint was written before it"
    return f"the last good checkpoint (episode {episode}) is kept: {run_dir / checkpoint.FILENAME}"


def end_episode(prog: Progress, stats: dict, log: RunLog, bar: tqdm) -> None:
    summary = prog.tally.summary()
    log.episode(prog.episode, summary, prog.tally.counts(), stats, prog.steps)
    bar.update(1)
    bar.set_postfix(
        acc100=f"{summary['accuracy_last100']:.2f}",
        expl=f"{stats['exploration']:.3f}",
        refresh=False,
    )


def flat_config(cfg: Config) -> dict:
    out = {}

    def walk(prefix: str, node):
        for key, value in node.items():
            if isinstance(value, dict):
                walk(f"{prefix}{key}.", value)
            else:
                out[f"{prefix}{key}"] = value

    walk("", asdict(cfg))
    return out
