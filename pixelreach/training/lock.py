"""One process per run directory: an exclusive flock on <run dir>/run.lock, held until the
process exits (the kernel drops it even on a kill -9, so a crashed run never stays locked)."""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

FILENAME = "run.lock"
_held: dict[Path, int] = {}  # flock is per open file: a second open in this process would clash


class LockedError(RuntimeError):
    """Another process holds the run directory."""


def hold(run_dir: str | Path) -> None:
    """Lock ``run_dir`` (which must exist) for the life of this process; LockedError if taken."""
    run_dir = Path(run_dir).resolve()
    if run_dir in _held:
        return
    path = run_dir / FILENAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise LockedError(f"{run_dir} is in use by another pixelreach process") from None
    _held[run_dir] = fd


def is_held_elsewhere(run_dir: str | Path) -> bool:
    """Whether another process holds ``run_dir``, found without creating anything in it."""
    run_dir = Path(run_dir).resolve()
    path = run_dir / FILENAME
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
