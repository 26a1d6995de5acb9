"""The command-line apps: Hydra entry points over the configs shipped in pixelreach/conf, and
the job that train.py runs inside Hydra (validate, train, and turn failures into one line).

Installed as console scripts (``pixelreach-train``, ``pixelreach-evaluate``), reachable as
``python -m pixelreach train|evaluate ...``, and wrapped by the repository's train.py and
evaluate.py. The configs live inside the package, so an installed wheel runs from any directory.
Torch, Hydra and the rest are imported inside the entry points, so that a Ctrl-C while they load
is one line too; run_job runs once they are loaded, inside Hydra.
"""

from __future__ import annotations

import json
import logging
import shutil
import signal
import sys
import traceback
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from pixelreach.training import startup

if TYPE_CHECKING:
    from omegaconf import DictConfig

    from pixelreach.training.config import Config

CONFIGS = "pkg://pixelreach.conf"
log = logging.getLogger("pixelreach")


def hold_stop_signals(before) -> None:
    """Give back the signals train.py and evaluate.py blocked at their first line (the mask
    ``before`` it), but the stop signals, which wait for the app's handlers (startup.install)."""
    signal.pthread_sigmask(signal.SIG_SETMASK, set(before) | set(startup.SIGNALS))


def train() -> None:
    """``pixelreach-train [overrides]``: train (``-m`` sweeps), the report's values by default."""
    # The stop signals (Ctrl-C, SIGTERM, SIGHUP, ...) are recorded until the loop's own handler
    # takes over, and acted on after the imports, after the checks, and before the run starts
    # (training/startup.py).
    startup.install()
    try:
        import hydra

        from pixelreach.cli import checks, resume
        from pixelreach.training import config

        startup.check()
        bad = checks.bad_agent_choice(sys.argv[1:])
        if bad:  # Hydra's own message for an unknown group option spans several lines
            print(f"error: bad config: {bad}", file=sys.stderr)
            sys.exit(2)
        config.register()
        resume.TYPED[:] = sys.argv
        try:
            sys.argv[1:] = checks.prepare(sys.argv[1:])
        except checks.Refused as err:
            checks.refuse(err)
        except checks.Done as done:
            print(done)
            sys.exit(0)
        startup.check()
        hydra.main(version_base="1.3", config_path=CONFIGS, config_name="config")(run_job)()
    except KeyboardInterrupt as err:  # while starting up: nothing to resume
        print(f"error: interrupted ({err or 'SIGINT'}) before training started", file=sys.stderr)
        sys.exit(130)
    finally:  # however it ends, what it wrote is final: a signal now would only kill the exit
        startup.done()


def evaluate_main() -> None:
    """``pixelreach-evaluate checkpoint=<run dir> [episodes=100] [sim_gap=true]``."""
    startup.install()  # as train(): recorded while loading, raised where it lands once playing
    try:
        import hydra

        from pixelreach.cli import checks
        from pixelreach.training import evaluate

        startup.check()
        evaluate.register()
        try:
            check_evaluate(sys.argv[1:])
        except checks.Refused as err:
            checks.refuse(err)
        startup.check()
        hydra.main(version_base="1.3", config_path=CONFIGS, config_name="evaluate")(evaluate.cli)()
    except KeyboardInterrupt as err:  # its results are written at the end, atomically
        why = err or "SIGINT"
        print(f"error: interrupted ({why}) before the results were written", file=sys.stderr)
        sys.exit(130)
    finally:
        startup.done()


def check_evaluate(argv: list[str]) -> None:
    """evaluate.py's overrides compose (a type, an unknown key), under any of Hydra's flags, or
    Refused in one line where Hydra's own message spans several. Its schema must be registered
    first."""
    import difflib

    from hydra import compose, initialize_config_module
    from hydra.errors import HydraException
    from omegaconf import OmegaConf

    from pixelreach.checks import ConfigError
    from pixelreach.cli import checks
    from pixelreach.training.evaluate import EvalConfig

    args = checks.hydra_args(argv, "evaluate")
    if any(getattr(args, flag) for flag in checks.HYDRA_ONLY):
        return  # another config, a completion query: Hydra's own
    keys = list(OmegaConf.structured(EvalConfig))
    parsed = checks.parse(args.overrides, "evaluate")
    for o in parsed:
        key = o.key_or_group
        if key not in keys and key.split(".")[0].split("/")[0] != "hydra":
            near = difflib.get_close_matches(key, keys, n=1, cutoff=0.8)
            hint = f"; did you mean {near[0]}?" if near else ""
            raise checks.Refused(
                f"bad config: {o.input_line}: {key!r} is not a key of evaluate{hint} "
                f"({checks.called_as('evaluate')} --help lists them)"
            )
    checks.refuse_deletions(parsed, lambda key: None, lambda key: False)
    try:
        with initialize_config_module("pixelreach.conf", version_base="1.3"):
            cfg = compose("evaluate", overrides=list(args.overrides))
    except HydraException as err:
        raise checks.Refused(f"bad config: {checks.one_line(err)}") from None
    if OmegaConf.is_missing(cfg, "checkpoint"):
        return  # evaluate.cli says it is required
    try:  # each argument within its bound, as train's keys (EvalConfig.validate)
        OmegaConf.to_object(cfg).validate()
    except ConfigError as err:
        raise checks.Refused(f"bad config: {err}") from None


def run_job(cfg: DictConfig) -> float | None:
    """Accuracy over the last 100 episodes (what a sweeper maximises); None for a job that failed
    or did not start: no score, which Optuna's sweeper records as a failed trial (a NaN would
    make it raise and end the search)."""
    # Imported here, as in train(): a console script imports this module with no signal held.
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode
    from hydra.utils import to_absolute_path

    from pixelreach.cli import resume
    from pixelreach.training import sweep

    hydra_cfg = HydraConfig.get()
    in_sweep = hydra_cfg.mode == RunMode.MULTIRUN
    run_dir = Path(hydra_cfg.runtime.output_dir)
    if not in_sweep:
        try:
            return _run(cfg, run_dir, None)
        finally:  # however it ended (an exit included): no run.lock stays behind
            resume.release(run_dir)
    sweep_dir = Path(to_absolute_path(str(hydra_cfg.sweep.dir)))
    if sweep.JOB.sweep_dir is None:
        sweep.JOB.install(sweep_dir)
    sweep.JOB.start()  # a signal from now on is recorded; one before wrote the stop flag
    try:
        if sweep.stopped(sweep_dir):
            return sweep.mark_not_started(run_dir)
        return _run(cfg, run_dir, sweep_dir)
    finally:
        resume.release(run_dir)
        sweep.JOB.end()


def _run(cfg: DictConfig, run_dir: Path, sweep_dir: Path | None) -> float | None:
    from hydra.core.hydra_config import HydraConfig
    from hydra.utils import to_absolute_path
    from omegaconf import OmegaConf

    from pixelreach.checks import ConfigError
    from pixelreach.cli import resume
    from pixelreach.training import agents, checkpoint, sweep
    from pixelreach.training.checkpoint import CheckpointError
    from pixelreach.training.config import validate
    from pixelreach.training.loop import Interrupted, NonFiniteError
    from pixelreach.training.metrics import window_name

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
        resume.hold(run_dir)
        named = resume.named_train_keys(list(HydraConfig.get().overrides.task))
        if typed.train.resume:
            if in_sweep:  # outside a sweep, checks.prepare did before Hydra started
                resume.check(typed.train.resume, "cpu", typed.train, named)
            resume.record(run_dir)  # only a resume that will run is logged
        results = train_repeats(typed, run_dir, in_sweep, named)
    except resume.LockedError as err:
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
    except OSError as err:  # a full disk, a file size limit: the last checkpoint stays
        where = f" {err.filename}" if err.filename else ""
        resumable = (run_dir / checkpoint.FILENAME).exists()
        return _fail(  # a new run that failed before its first checkpoint: gone, as if stopped
            run_dir,
            f"cannot write{where}: {err.strerror or err}"
            + (f"; resume with train.resume={run_dir}" if resumable else ""),
            in_sweep,
            code=1,
            keep=resumable or not new,
        )
    except Exception as err:  # a sweep job logs its own failure and lets the others run
        if not in_sweep:
            raise
        return _fail(
            run_dir, f"{type(err).__name__}: {err}", in_sweep, code=1, detail=traceback.format_exc()
        )
    (run_dir / "failed.json").unlink(missing_ok=True)  # an earlier failure, resumed since
    key = agents.agent_class(typed.agent).headline(typed.agent)
    shown = window_name(key, results["episodes"])  # accuracy_last6 after 6 episodes
    log.info("%s %.3f after %d episodes (%s)", shown, results[key], results["episodes"], run_dir)
    return float(results[key])


def train_repeats(
    cfg: Config, run_dir: Path, in_sweep: bool, named: frozenset[str] | None = None
) -> dict:
    """One run, or ``train.repeats`` seeds in seed_<n>/ subdirectories, scored by their mean.

    Resuming the parent directory continues them all: finished seeds are read back, the
    interrupted one resumes, the ones not yet begun start. A resume keeps the run's train.*
    but for the keys in ``named`` (config.train_settings)."""
    import numpy as np

    from pixelreach.cli.resume import repeats_parent, seed_config
    from pixelreach.training.files import write_json
    from pixelreach.training.loop import Interrupted, train

    parent = repeats_parent(cfg.train.resume) if cfg.train.resume else None
    if cfg.train.repeats == 1 and parent is None:
        return train(cfg, run_dir, in_sweep=in_sweep, named=named)
    base = parent or cfg  # a resumed run keeps its own env/agent/seeds
    runs = []
    for seed in range(base.seed, base.seed + base.train.repeats):
        sub = run_dir / f"seed_{seed}"
        sub.mkdir(exist_ok=True)
        one = seed_config(base, cfg, seed, sub, named) if parent else replace(cfg, seed=seed)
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
) -> None:
    from pixelreach.training.files import write_json

    if in_sweep:  # recorded for the study; the sweep goes on
        log.error(message)
        write_json(
            {"error": message, "exit_code": code, "traceback": detail}, run_dir / "failed.json"
        )
        return None
    if not keep and _nothing_kept(run_dir):
        shutil.rmtree(run_dir, ignore_errors=True)  # nothing half-written is left behind
    print(f"error: {message}", file=sys.stderr)
    sys.exit(code)


def _nothing_kept(run_dir: Path) -> bool:
    """A new run's directory holding nothing a run keeps: Hydra's record, the log, the lock
    and TensorBoard's first events (checks.prepare found it new or empty)."""
    from pixelreach.cli import resume

    early = (".hydra", "train.log", resume.LOCK, "by_step")
    return run_dir.is_dir() and all(
        p.name in early or p.name.startswith("events.out.tfevents.") for p in run_dir.iterdir()
    )
