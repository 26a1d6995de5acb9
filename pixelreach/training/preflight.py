"""Checks made on train.py's command line before Hydra runs, because Hydra creates the run
directory, .hydra/ and train.log before the task function starts: a refused command must leave
nothing behind, not even an empty directory, and must not touch the directory it named.

For one run (no ``-m``) the config is composed and validated here, the run directory and any
``train.resume`` target are checked, the directory is created and locked, and its path is pinned
on the command line so Hydra uses exactly that one. evaluate.py's overrides are composed here
too. Every refusal is one line and exit 2.
"""

from __future__ import annotations

import os
import shutil
import sys
from importlib import resources
from pathlib import Path

from hydra import compose, initialize_config_module
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import DictConfig, open_dict

from pixelreach import checks
from pixelreach.training import agents, lock, resume
from pixelreach.training.checkpoint import CheckpointError
from pixelreach.training.config import UNKNOWN, Config, is_key, register, validate
from pixelreach.training.overrides import (
    Refused,
    check_sweep,
    composed,
    one_line,
    parse,
)

MULTIRUN = ("-m", "--multirun")


def prepare(argv: list[str]) -> list[str]:
    """``argv`` to hand to Hydra (with the run directory pinned), or Refused."""
    if any(a.startswith("-") and a not in MULTIRUN for a in argv):
        return argv  # --cfg, --help, --config-name ...: Hydra's own options, its own checks
    overrides = [a for a in argv if a not in MULTIRUN]
    if os.environ.get("HYDRA_FULL_ERROR") == "1":
        return argv  # the way to Hydra's own messages, each with its full trace
    parsed = parse(overrides)
    try:
        refuse_unknown_keys(parsed)
    except checks.ConfigError as err:
        raise Refused(f"bad config: {err}") from None
    if len(overrides) < len(argv):
        check_sweep(overrides, parsed)
        return argv  # each job validates itself and the sweep reports the failures
    cfg = composed(overrides)
    run_dir = Path(str(cfg.hydra.run.dir)).expanduser()
    typed = validated(cfg)
    try:
        saved = check_run_dir(run_dir, typed, resume.named_train_keys(overrides))
    except OSError as err:  # a name too long, a folder that cannot be read
        raise Refused(cannot_use("hydra.run.dir", run_dir, err)) from None
    if saved is not None:
        refuse_unhonoured(overrides, typed, saved)
    claim(run_dir)
    return [*argv, f"hydra.run.dir={quote(str(run_dir.resolve()))}"]


def refuse_unhonoured(overrides: list[str], typed: Config, saved: Config) -> None:
    """A resume's override of a key it would not honour (resume.unhonoured), refused."""
    keys = [o.partition("=")[0].lstrip("+~") for o in overrides]
    kept = [o for o, k in zip(overrides, keys, strict=True) if k.startswith(resume.HONOURED)]
    if len(kept) == len(overrides):
        return
    why = resume.unhonoured(typed, validated(composed(kept)), saved, keys)
    if why:
        raise Refused(f"bad config: {why}")


def config_of(overrides: list[str]) -> Config:
    """The validated config train.py would run with these overrides (no sweep), or Refused."""
    register()
    try:
        refuse_unknown_keys(OverridesParser.create().parse_overrides(overrides))
    except HydraException as err:
        raise Refused(f"bad overrides: {one_line(err)}") from None
    except checks.ConfigError as err:
        raise Refused(f"bad config: {err}") from None
    return validated(composed(overrides))


def check_evaluate(argv: list[str]) -> None:
    """evaluate.py's overrides compose (a type, an unknown key), or Refused in one line where
    Hydra's own message spans several. Its schema must be registered first."""
    if any(a.startswith("-") for a in argv):
        return  # --help, --cfg ...: Hydra's own options
    parse(argv)
    try:
        with initialize_config_module("pixelreach.conf", version_base="1.3"):
            compose("evaluate", overrides=argv)
    except HydraException as err:
        raise Refused(f"bad config: {one_line(err)}") from None


def validated(cfg: DictConfig) -> Config:
    with open_dict(cfg):
        del cfg["hydra"]
    try:
        return validate(cfg)
    except ValueError as err:
        raise Refused(f"bad config: {err}") from None


def refuse_unknown_keys(parsed) -> None:
    """A key the schema lacks, however it is spelled (``agent.gama=``, ``+agent.gama=``)."""
    groups = {p.name for p in resources.files("pixelreach.conf").iterdir() if p.is_dir()}
    groups.add("agent")  # its choices are the agent registry's, stored by agents.register
    # Without agent=, a preset (+experiment=reach_sac) may choose any agent: a key of none is
    # refused here, and the composed config checks the rest against the agent it has.
    kinds = agents.kinds()
    for o in parsed:  # the agents chosen (several in a sweep): their fields are agent.<key>
        if o.key_or_group == "agent":
            kinds = tuple(
                str(v) for v in (o.sweep_iterator() if o.is_sweep_override() else [o.value()])
            )
    for o in parsed:
        key = o.key_or_group
        if key in groups or "/" in key or key.split(".")[0] == "hydra":
            continue
        if not is_key(key, kinds):
            value = o.input_line.partition("=")[2] if o.is_sweep_override() else o.value()
            checks.require(key, value, False, UNKNOWN)


def check_run_dir(run_dir: Path, cfg: Config, named: frozenset[str]) -> Config | None:
    """Refused unless ``run_dir`` can take this run; the resumed run's config, if one is."""
    here = Path.cwd().resolve()
    if str(run_dir) in ("", ".") or run_dir.resolve() == here:
        raise Refused(
            f"hydra.run.dir={str(run_dir)!r} is the current directory: a run needs a directory "
            "of its own (leave hydra.run.dir out for outputs/runs/<time>)"
        )
    if lock.is_held_elsewhere(run_dir):
        raise Refused(f"{run_dir} is in use by another pixelreach process (a run still going)")
    saved = None
    if cfg.train.resume:
        try:
            saved = resume.check(cfg.train.resume, "cpu", cfg.train, named)
        except (FileNotFoundError, CheckpointError) as err:
            raise Refused(str(err)) from None
        except checks.ConfigError as err:  # the run's own train.* with those named here
            raise Refused(f"bad config: {err}") from None
    if run_dir.exists() and not run_dir.is_dir():
        raise Refused(f"hydra.run.dir={run_dir} is a file, not a directory")
    # run.lock alone is a start that was killed before it wrote anything: free, not a run
    left = [p for p in run_dir.iterdir() if p.name != lock.FILENAME] if run_dir.is_dir() else []
    if not cfg.train.resume and left:
        raise Refused(
            f"hydra.run.dir={run_dir} is not empty: a new run needs a new or empty directory "
            f"(to continue a run there, train.resume={run_dir})"
        )
    return saved


def claim(run_dir: Path) -> None:
    """The run directory, created and locked for this process; Refused naming the path and the
    cause where the filesystem will not have it, with any folder made here removed again."""
    made = next((p for p in reversed([run_dir, *run_dir.parents]) if not p.exists()), None)
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        lock.hold(run_dir)
    except lock.LockedError as err:
        raise Refused(str(err)) from None
    except OSError as err:
        if made is not None and made.is_dir():
            shutil.rmtree(made, ignore_errors=True)  # only folders this call created
        raise Refused(cannot_use("hydra.run.dir", run_dir, err)) from None


def cannot_use(key: str, path: Path, err: OSError) -> str:
    where = f" ({err.filename})" if err.filename and str(err.filename) != str(path) else ""
    return f"{key}={path}: cannot create the run's files there{where}: {err.strerror or err}"


def quote(path: str) -> str:
    """A path as one Hydra override value, whatever ``=``, ``,`` or quotes it holds."""
    return "'" + path.replace("\\", "\\\\").replace("'", "\\'") + "'"


def refuse(err: Refused) -> None:
    print(f"error: {err}", file=sys.stderr)
    sys.exit(2)
