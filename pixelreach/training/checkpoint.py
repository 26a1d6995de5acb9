"""One checkpoint bundle per run: plain data only, written atomically, read back with
``torch.load(weights_only=True)``.

A bundle holds tensors, Python numbers, strings, None, and lists/tuples/dicts of them, plus a
format version: no pickled classes, so loading a file someone sent you cannot run code, and no
module paths, so moving code never breaks an old run. Anything else is refused in one line.
"""

from __future__ import annotations

import errno
import os
import pickle
import random
import resource
import shutil
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import torch

from pixelreach.training.files import atomic_path

FILENAME = "checkpoint.pt"
FORMAT = 2  # 1: the pickled bundles of pixelreach 0.1, which are refused now
KEYS = ("format", "agent", "env", "progress", "rng", "config")


class CheckpointError(ValueError):
    """Not a checkpoint this version can read; the message says why in one line."""


def rng_states() -> dict[str, Any]:
    """The process-wide generators, as plain data."""
    kind, keys, pos, has_gauss, cached = np.random.get_state()
    return {
        "python": random.getstate(),
        "numpy": [kind, torch.from_numpy(keys.copy()), pos, has_gauss, cached],
        "torch": torch.get_rng_state(),
        "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
    }


def restore_rng(states: dict[str, Any]) -> None:
    version, internal, gauss = states["python"]
    random.setstate((version, tuple(internal), gauss))
    kind, keys, pos, has_gauss, cached = states["numpy"]
    np.random.set_state((kind, keys.numpy(), pos, has_gauss, cached))
    torch.set_rng_state(states["torch"])
    if states.get("cuda") is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(states["cuda"])


def write_failure(path: Path) -> tuple[int, str]:
    """(errno, why) of a write that failed without saying why: a full disk, the shell's file
    size limit (``ulimit -f``), else an I/O error."""
    if shutil.disk_usage(path.parent).free < 2**20:
        return errno.ENOSPC, os.strerror(errno.ENOSPC)
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    if limit != resource.RLIM_INFINITY:
        return errno.EFBIG, f"file too large for the file size limit (ulimit -f) of {limit} bytes"
    return errno.EIO, os.strerror(errno.EIO)


def save(bundle: dict[str, Any], path: str | Path) -> Path:
    """Write ``bundle`` (every key of KEYS but format) to ``path``, atomically."""
    try:
        with atomic_path(path) as tmp:
            torch.save({**bundle, "format": FORMAT}, tmp)
    except RuntimeError:  # torch reports a failed write (a full disk, say) as a RuntimeError
        raise OSError(*write_failure(Path(path)), str(path)) from None
    return Path(path)


def resolve(location: str | Path) -> Path:
    """A checkpoint file, or the one inside a run directory."""
    path = Path(location).expanduser()
    if path.is_dir():
        path = path / FILENAME
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {location}")
    return path


def load(location: str | Path) -> dict[str, Any]:
    """The bundle at ``location`` (a run directory or its checkpoint.pt), on the CPU.

    FileNotFoundError when there is none; CheckpointError for a file that holds anything but
    plain data, is truncated or corrupt, or lacks a key (its message, to follow the path)."""
    path = resolve(location)
    try:
        with warnings.catch_warnings():  # torch warns about the protocol of foreign pickles
            warnings.simplefilter("ignore")
            bundle = torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError:
        raise CheckpointError(
            "holds objects that are not plain data (tensors, numbers, strings): refused "
            "unread (checkpoints of pixelreach 0.1 were pickled objects and are not readable)"
        ) from None
    except Exception as err:  # truncated, zero bytes, not a torch file at all
        raise CheckpointError(f"is not a readable checkpoint ({type(err).__name__})") from None
    if not isinstance(bundle, dict) or bundle.get("format") != FORMAT:
        found = bundle.get("format") if isinstance(bundle, dict) else type(bundle).__name__
        raise CheckpointError(f"is not a pixelreach checkpoint of format {FORMAT} (found {found})")
    missing = [k for k in KEYS if k not in bundle]
    if missing:
        raise CheckpointError(f"is a checkpoint without {', '.join(missing)}")
    return bundle


def non_finite(tree: Any, path: str = "") -> list[str]:
    """Paths of the floating-point tensors in ``tree`` that hold NaN or inf (a run stopped on a
    non-finite loss saves such weights; played greedily they would look like a policy)."""
    if isinstance(tree, torch.Tensor):
        bad = tree.is_floating_point() and not bool(torch.isfinite(tree).all())
        return [path or "tensor"] if bad else []
    if isinstance(tree, dict):
        items = tree.items()
    elif isinstance(tree, (list, tuple)):
        items = enumerate(tree)
    else:
        return []
    return [p for k, v in items for p in non_finite(v, f"{path}.{k}" if path else str(k))]
