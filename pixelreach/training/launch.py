"""What train.py runs inside Hydra: validate, train, and turn failures into one clear line."""

from __future__ import annotations

import json
import logging
import shutil
import signal
import sys
import traceback
from dataclasses import replace
from pathlib import Path

import numpy as np
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf

from pixelreach.checks import ConfigError
from pixelreach.training import agents, checkpoint, lock, resume, startup, sweep
from pixelreach.training.checkpoint import CheckpointError
from pixelreach.training.config import Config, validate
from pixelreach.training.files import write_json
from pixelreach.training.loop import Interrupted, NonFiniteError, train

log = logging.getLogger("pixelreach")


def run_job(cfg: DictConfig) -> float:
    """Accuracy over the last 100 episodes (what a sweeper maximises); NaN for a failed job."""
    hydra_cfg = HydraConfig.get()
    in_sweep = hydra_cfg.mode == RunMode.MULTIRUN
    run_dir = Path(hydra_cfg.runtime.output_dir)
    if not in_sweep:
        return _run(cfg, run_dir, None)
    sweep_dir = Path(to_absolute_path(str(hydra_cfg.sweep.dir)))
    if sweep.JOB.sweep_dir is None:
        sweep.JOB.install(sweep_dir)
    if sweep.stopped(sweep_dir):
        return sweep.mark_not_started(run_dir)
    sweep.JOB.start()
    try:
        return _run(cfg, run_dir, sweep_dir)
    finally:
        sweep.JOB.end()


def _run(cfg: DictConfig, run_dir: Path, sweep_dir: Path | None) -> float:
    in_sweep = sweep_dir is not None
    # A refused new run leaves no directory behind; a resumed one's directory is the user's.
    new = not OmegaConf.select(cfg, "train.resume")
    try:
        typed = validate(cfg)
    except ValueError as err:
        return _fail(run_dir, f"bad config: {err}", in_sweep, code=sweep.REFUSED, keep=not new)
    if typed.train.resume:  # against where the command ran, whatever hydra.job.chdir did
        typed = replace(
            typed, train=replace(typed.train, resume=to_absolute_path(typed.train.resume))
        )
    try:
        startup.check()  # a Ctrl-C while Hydra composed the config
        lock.hold(run_dir)
        named = resume.named_train_keys(list(HydraConfig.get().overrides.task))
        if typed.train.resume:
            if in_sweep:  # outside a sweep, preflight checked it before Hydra started
                resume.check(typed.train.resume, "cpu", typed.train, named)
            resume.record(run_dir)  # only a resume that will run is logged
        results = train_repeats(typed, run_dir, in_sweep, named)
    except lock.LockedError as err:
        return _fail(run_dir, str(err), in_sweep, code=sweep.REFUSED)
    except Interrupted as err:
        if in_sweep:
            sweep.stop(sweep_dir, signal.SIGINT)
        resumable = (run_dir / checkpoint.FILENAME).exists()
        return _fail(run_dir, str(err), in_sweep, code=sweep.INTERRUPTED, keep=resumable or not new)
    except KeyboardInterrupt as err:  # before the loop's handler was up, or after it
        resumable = (run_dir / checkpoint.FILENAME).exists()
        return _fail(
            run_dir,
            f"interrupted ({err or 'SIGINT'}) "
            + (f"; resume with train.resume={run_dir}" if resumable else "before training started"),
            in_sweep,
            code=sweep.INTERRUPTED,
            keep=resumable or not new,  # a new run stopped before its first checkpoint: gone
        )
    except NonFiniteError as err:
        return _fail(run_dir, str(err), in_sweep, code=1)
    except (FileNotFoundError, CheckpointError) as err:  # train.resume: none, or not one of ours
        return _fail(run_dir, str(err), in_sweep, code=sweep.REFUSED, keep=not new)
    except ConfigError as err:  # a resume's own train.* with those the command line named
        return _fail(run_dir, f"bad config: {err}", in_sweep, code=sweep.REFUSED, keep=not new)
    except OSError as err:  # a full disk, a read-only directory: the last checkpoint stays
        where = f" {err.filename}" if err.filename else ""
        return _fail(run_dir, f"cannot write{where}: {err.strerror or err}", in_sweep, code=1)
    except Exception as err:  # a sweep job logs its own failure and lets the others run
        if not in_sweep:
            raise
        return _fail(
            run_dir, f"{type(err).__name__}: {err}", in_sweep, code=1, detail=traceback.format_exc()
        )
    (run_dir / "failed.json").unlink(missing_ok=True)  # an earlier failure, resumed since
    key = agents.agent_class(typed.agent).headline(typed.agent)
    log.info("%s %.3f after %d episodes (%s)", key, results[key], results["episodes"], run_dir)
    return float(results[key])


def train_repeats(
    cfg: Config, run_dir: Path, in_sweep: bool, named: frozenset[str] | None = None
) -> dict:
    """One run, or ``train.repeats`` seeds in seed_<n>/ subdirectories, scored by their mean.

    Resuming the parent directory continues them all: finished seeds are read back, the
    interrupted one resumes, the ones not yet begun start. A resume keeps the run's train.*
    but for the keys in ``named`` (resume.train_settings)."""
    parent = resume.repeats_parent(cfg.train.resume) if cfg.train.resume else None
    if cfg.train.repeats == 1 and parent is None:
        return train(cfg, run_dir, in_sweep=in_sweep, named=named)
    base = parent or cfg  # a resumed run keeps its own env/agent/seeds
    runs = []
    for seed in range(base.seed, base.seed + base.train.repeats):
        sub = run_dir / f"seed_{seed}"
        sub.mkdir(exist_ok=True)
        one = resume.seed_config(base, cfg, seed, sub, named) if parent else replace(cfg, seed=seed)
        done = _finished(sub, one.train.episodes)
        if done is not None:
            runs.append(done)
            continue
        try:
            runs.append(train(one, sub, in_sweep=in_sweep, named=named))
        except Interrupted as err:  # resume the whole run, not this seed inside it
            hint = str(err).replace(f"train.resume={sub}", f"train.resume={run_dir}")
            raise Interrupted(f"seed_{seed}: {hint}") from None
    results = {
        "episodes": runs[0]["episodes"],
        "seeds": [r["config"]["seed"] for r in runs],
        "accuracy_last100": float(np.mean([r["accuracy_last100"] for r in runs])),
        "accuracy_last100_per_seed": [r["accuracy_last100"] for r in runs],
        "accuracy_original": float(np.mean([r["accuracy_original"] for r in runs])),
    }
    write_json(results, run_dir / "results.json")
    return results


def _finished(run_dir: Path, episodes: int) -> dict | None:
    path = run_dir / "results.json"
    if not path.is_file():
        return None
    results = json.loads(path.read_text())
    return results if results.get("episodes", 0) >= episodes else None


def _fail(
    run_dir: Path, message: str, in_sweep: bool, code: int, keep: bool = True, detail: str = ""
) -> float:
    if in_sweep:  # recorded for the study; the sweep goes on
        log.error(message)
        write_json(
            {"error": message, "exit_code": code, "traceback": detail}, run_dir / "failed.json"
        )
        return float("nan")
    if not keep and _nothing_kept(run_dir):
        shutil.rmtree(run_dir, ignore_errors=True)  # nothing half-written is left behind
    print(f"error: {message}", file=sys.stderr)
    sys.exit(code)


def _nothing_kept(run_dir: Path) -> bool:
    """A new run's directory holding nothing a run keeps: Hydra's record, the log, the lock
    and TensorBoard's first events (the preflight found it new or empty)."""
    early = (".hydra", "train.log", lock.FILENAME, "by_step")
    return run_dir.is_dir() and all(
        p.name in early or p.name.startswith("events.out.tfevents.") for p in run_dir.iterdir()
    )
