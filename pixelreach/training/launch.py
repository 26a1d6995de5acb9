"""What train.py runs inside Hydra: validate, train, and turn failures into one clear line."""

from __future__ import annotations

import logging
import shutil
import sys
import traceback
from dataclasses import replace
from pathlib import Path

import numpy as np
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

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
    try:
        typed = validate(cfg)
    except ValueError as err:
        return _fail(run_dir, f"bad config: {err}", in_sweep, code=2, keep=False)
    try:
        results = train_repeats(typed, run_dir, in_sweep)
    except Interrupted as err:
        return _fail(run_dir, str(err), in_sweep, code=130)
    except NonFiniteError as err:
        return _fail(run_dir, str(err), in_sweep, code=1)
    except (FileNotFoundError, CheckpointError) as err:  # train.resume: none, or not one of ours
        return _fail(run_dir, str(err), in_sweep, code=2, keep=False)
    except Exception as err:  # a sweep job logs its own failure and lets the others run
        if not in_sweep:
            raise
        return _fail(
            run_dir, f"{type(err).__name__}: {err}", in_sweep, code=1, detail=traceback.format_exc()
        )
    key = "accuracy_original" if typed.train.original_accuracy else "accuracy_last100"
    log.info("%s %.3f after %d episodes (%s)", key, results[key], results["episodes"], run_dir)
    return float(results[key])


def train_repeats(cfg: Config, run_dir: Path, in_sweep: bool) -> dict:
    """One run, or ``train.repeats`` seeds in seed_<n>/ subdirectories, scored by their mean."""
    if cfg.train.repeats == 1:
        return train(cfg, run_dir, in_sweep=in_sweep)
    runs = []
    for seed in range(cfg.seed, cfg.seed + cfg.train.repeats):
        sub = run_dir / f"seed_{seed}"
        sub.mkdir(exist_ok=True)
        runs.append(train(replace(cfg, seed=seed), sub, in_sweep=in_sweep))
    results = {
        "episodes": runs[0]["episodes"],
        "seeds": [r["config"]["seed"] for r in runs],
        "accuracy_last100": float(np.mean([r["accuracy_last100"] for r in runs])),
        "accuracy_last100_per_seed": [r["accuracy_last100"] for r in runs],
        "accuracy_original": float(np.mean([r["accuracy_original"] for r in runs])),
    }
    write_json(results, run_dir / "results.json")
    return results


def _fail(
    run_dir: Path, message: str, in_sweep: bool, code: int, keep: bool = True, detail: str = ""
) -> float:
    if in_sweep:  # recorded for the study; the sweep goes on
        log.error(message)
        write_json(
            {"error": message, "exit_code": code, "traceback": detail}, run_dir / "failed.json"
        )
        return float("nan")
    if not keep and _only_hydra_files(run_dir):
        shutil.rmtree(run_dir, ignore_errors=True)  # nothing half-written is left behind
    print(f"error: {message}", file=sys.stderr)
    sys.exit(code)


def _only_hydra_files(run_dir: Path) -> bool:
    return run_dir.is_dir() and all(p.name in (".hydra", "train.log") for p in run_dir.iterdir())
