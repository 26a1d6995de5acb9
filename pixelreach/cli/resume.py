"""A run directory's continuity: one process at a time holds it (an exclusive flock on
<run dir>/run.lock, held until the process exits; the kernel drops it even on a kill -9, so a
crashed run never stays locked), and what ``train.resume=<run dir or checkpoint.pt>`` may point
at, checked before anything is written: a run's own checkpoint that this version reads back
whole (config, weights, replay, env state), or a ``train.repeats`` run's parent directory (its
seed_<n>/ runs)."""

from __future__ import annotations

import fcntl
import os
import shlex
import sys
from dataclasses import asdict, replace
from datetime import datetime
from enum import Enum
from pathlib import Path

from omegaconf import OmegaConf

from pixelreach import checks
from pixelreach.env import PixelReachEnv
from pixelreach.training import agents, checkpoint
from pixelreach.training.checkpoint import CheckpointError
from pixelreach.training.config import (
    Config,
    TrainConfig,
    env_kwargs,
    register,
    train_settings,
)
from pixelreach.training.files import write_text
from pixelreach.training.progress import Progress

LOG = Path(".hydra") / "resumes.log"
LOCK = "run.lock"
_held: dict[Path, int] = {}  # flock is per open file: a second open in this process would clash
TYPED: list[str] = []  # train's command line as typed (checks.prepare drops a resume's no-ops)


class LockedError(RuntimeError):
    """Another process holds the run directory."""


def hold(run_dir: str | Path) -> None:
    """Lock ``run_dir`` (which must exist) for the life of this process; LockedError if taken."""
    run_dir = Path(run_dir).resolve()
    if run_dir in _held:
        return
    path = run_dir / LOCK
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise LockedError(f"{run_dir} is in use by another pixelreach process") from None
        if _same_file(fd, path):
            break
        os.close(fd)  # released (unlinked) between our open and our lock: take the new one
    _held[run_dir] = fd


def release(run_dir: str | Path) -> None:
    """Unlock ``run_dir`` at the end of this process's run, removing run.lock: a finished run
    keeps no lock file. Unlinked while still held, so a process that opened it meanwhile finds
    it gone once it has the lock, and opens the path anew (hold)."""
    fd = _held.pop(Path(run_dir).resolve(), None)
    if fd is None:
        return
    path = Path(run_dir).resolve() / LOCK
    if _same_file(fd, path):
        path.unlink(missing_ok=True)
    os.close(fd)


def _same_file(fd: int, path: Path) -> bool:
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return False
    own = os.fstat(fd)
    return (own.st_dev, own.st_ino) == (st.st_dev, st.st_ino)


def is_held_elsewhere(run_dir: str | Path) -> bool:
    """Whether another process holds ``run_dir``, found without creating anything in it."""
    run_dir = Path(run_dir).resolve()
    path = run_dir / LOCK
    if run_dir in _held or not run_dir.is_dir() or not path.is_file():
        return False
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)  # closing drops the probe's lock
    return False


def started_with(run_dir: Path) -> dict | None:
    """A run's .hydra/config.yaml as written when it started (null keys unresolved), or None."""
    path = run_dir / ".hydra" / "config.yaml"
    if not path.is_file():
        return None
    saved = OmegaConf.to_container(OmegaConf.load(path), resolve=False)
    saved.pop("hydra", None)
    return saved


def run_config(run_dir: Path) -> Config | None:
    """The config a run started with (its .hydra/config.yaml), None if it has none."""
    saved = started_with(run_dir)
    if saved is None:
        return None
    register()  # its interpolations (lr: ${agent_default:lr}) need the resolvers
    return Config.from_dict(saved)


def repeats_parent(location: str | Path) -> Config | None:
    """The parent of a ``train.repeats`` run (no checkpoint of its own, seed_<n>/ runs in it):
    the config it started with; None for anything else."""
    path = Path(location)
    if not path.is_dir() or (path / checkpoint.FILENAME).exists():
        return None
    try:
        cfg = run_config(path)
    except Exception:
        return None
    return cfg if cfg is not None and cfg.train.repeats > 1 else None


def check(
    location: str | Path,
    device: str = "cpu",
    caller: TrainConfig | None = None,
    named: frozenset[str] | None = None,
) -> Config:
    """The config of the run at ``location``; refuse, with CheckpointError or FileNotFoundError
    in one line, anything but a run this version resumes, reading every part back as the loop
    will, so a bad one fails now. With ``caller``, also the train.* the resume would run with
    (train_settings: ConfigError)."""
    parent = repeats_parent(location)
    if parent is not None:
        if caller is not None:
            train_settings(parent.train, caller, named)
        for seed in range(parent.seed, parent.seed + parent.train.repeats):
            sub = Path(location) / f"seed_{seed}"
            if (sub / checkpoint.FILENAME).exists():
                check(sub, device)
        return parent
    try:
        bundle = checkpoint.load(location)
    except CheckpointError as err:
        raise CheckpointError(f"train.resume={location}: {err}") from None
    try:
        cfg = Config.from_dict(bundle["config"])
    except Exception as err:
        why = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise CheckpointError(
            f"train.resume={location}: its config no longer validates ({why})"
        ) from None
    try:
        progress = Progress.from_dict(bundle["progress"])
    except Exception as err:
        why = f"{type(err).__name__}: {err}"[:200]
        raise CheckpointError(
            f"train.resume={location}: its counters are unreadable ({why})"
        ) from None
    counts = {
        "episodes": progress.episode,
        "rows": len(progress.history),
        "outcomes": len(progress.tally.outcomes),
    }
    if len(set(counts.values())) != 1:
        raise CheckpointError(
            f"train.resume={location}: its counters disagree ({counts}): not one run's record"
        )
    if caller is not None:
        settings = train_settings(cfg.train, caller, named)
        checks.require(
            "train.episodes",
            settings.episodes,
            settings.episodes >= progress.episode,
            f"is below the {progress.episode} episodes the run has trained: a resume cannot "
            f"un-train (evaluate.py checkpoint={location} scores it as it is)",
        )
    bad = agents.unsound(bundle)
    if bad:
        raise CheckpointError(
            f"train.resume={location}: its agent state holds NaN or inf ({bad[0]}), "
            "nothing to continue from"
        )
    env = PixelReachEnv(**env_kwargs(cfg))
    try:
        agents.restore(bundle, cfg.agent, env, device, cfg.seed)
        env.set_state(bundle["env"])
    except Exception as err:  # a network or camera of another shape, a part missing
        why = str(err).strip().splitlines()[0][:200] if str(err).strip() else ""
        raise CheckpointError(
            f"train.resume={location}: does not fit its own config "
            f"({type(err).__name__}{': ' + why if why else ''})"
        ) from None
    finally:
        env.close()
    foreign = not_this_runs(cfg, Path(location))
    if foreign:
        raise CheckpointError(f"train.resume={location}: {foreign}")
    return cfg


HONOURED = ("train.", "device", "hydra.")  # what a resume takes from its command line


def honoured(overrides: list[str]) -> list[str]:
    """The overrides of keys a resume takes from its command line (HONOURED)."""
    return [o for o in overrides if o.partition("=")[0].lstrip("+~").startswith(HONOURED)]


def unhonoured(mine: dict, base: dict, saved: Config, named: list[str]) -> str | None:
    """The first key a resume's command line sets to other than the run's own value
    (``saved``), as ``key=value <why>``; None if none. ``mine`` and ``base`` are the leaves of
    the command line composed with and without its keys but train.*, device and hydra.*: a key
    it names is compared, and a key a group it chose (objective=gripper) sets where it differs
    from ``base``. A resume continues the run it resumes: only HONOURED keys are the command
    line's."""
    theirs = leaves(asdict(saved))
    for key in sorted(mine, key=lambda k: k not in named):  # a key as the user typed it first
        if key.startswith(HONOURED) or (key not in named and mine[key] == base.get(key)):
            continue
        if _plain(mine[key]) != _plain(theirs.get(key)):
            return not_honoured(key, mine[key], theirs.get(key))
    return None


def not_honoured(key: str, value, own) -> str:
    return (
        f"{key}={value!r} is not honoured by a resume: the run goes on with its own "
        f"{key}={own!r} (leave it out, or start a new run to change it)"
    )


def _plain(value):
    """A value as both sides hold it: a composed list, a saved tuple; an enum by its value."""
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value.value if isinstance(value, Enum) else value


def not_this_runs(cfg: Config, location: Path) -> str | None:
    """Why a checkpoint belongs to another run than the directory it sits in (the config that
    directory's run started with, .hydra/config.yaml), or None. Resuming such a file would
    rewrite this run's history with another's; train.* may differ (a resume sets them)."""
    run_dir = location.parent if location.suffix == ".pt" else location
    try:
        started = run_config(run_dir)
    except Exception:  # no readable record of its start: nothing to compare with
        return None
    if started is None:
        return None
    mine, theirs = leaves(asdict(cfg)), leaves(asdict(started))
    # A key the run left null took a default when it started (a robot's env.max_torque, say),
    # which the checkpoint holds: today's default may differ, and is no evidence of another run.
    unset = {k for k, v in leaves(started_with(run_dir) or {}).items() if v is None}
    # the agent first: a checkpoint of another agent differs in every agent key
    for key in sorted(set(mine) | set(theirs), key=lambda k: (k != "agent.kind", k)):
        if key.startswith("train.") or key == "device" or key in unset:
            continue
        if mine.get(key) != theirs.get(key):
            return (
                f"its checkpoint is another run's: {key}={mine.get(key)!r} where this "
                f"directory's run started with {key}={theirs.get(key)!r}"
            )
    return None


def leaves(tree: dict, prefix: str = "") -> dict:
    """A nested dict's values by dotted key."""
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out |= leaves(value, f"{prefix}{key}.")
        else:
            out[f"{prefix}{key}"] = value
    return out


def named_train_keys(overrides: list[str]) -> frozenset[str]:
    """The ``train.*`` keys a command line names (``train.episodes=3000`` -> ``episodes``)."""
    keys = (o.split("=", 1)[0].lstrip("+~") for o in overrides)
    return frozenset(k.split(".")[1] for k in keys if k.startswith("train."))


def seed_config(
    parent: Config, caller: Config, seed: int, sub: Path, named: frozenset[str] | None
) -> Config:
    """One seed of a repeats run: the run's env/agent, its train.* but for those the command
    line named (train_settings), and the caller's device."""
    train = train_settings(parent.train, caller.train, named)
    train = replace(train, repeats=parent.train.repeats, resume=None)
    if (sub / checkpoint.FILENAME).exists():
        train = replace(train, resume=str(sub))
    return replace(parent, seed=seed, train=train, device=caller.device)


def record(run_dir: Path) -> None:
    """Append this resume's time and command line to the run's .hydra/resumes.log."""
    path = run_dir / LOG
    old = path.read_text() if path.is_file() else ""
    line = f"{datetime.now().isoformat(timespec='seconds')} {shlex.join(TYPED or sys.argv)}\n"
    write_text(old + line, path)
