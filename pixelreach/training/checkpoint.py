"""One checkpoint bundle per run, written to a temp file and renamed, so a reader never sees a
half-written file; a bundle without the completion key is refused."""

from __future__ import annotations

import os
import random
from pathlib import Path
from typing import Any

import numpy as np
import torch

FILENAME = "checkpoint.pt"
_COMPLETE = "__complete__"


def rng_states() -> dict[str, Any]:
    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),
        "torch": torch.get_rng_state(),
        "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
    }


def restore_rng(states: dict[str, Any]) -> None:
    random.setstate(states["python"])
    np.random.set_state(states["numpy"])
    torch.set_rng_state(states["torch"])
    if states.get("cuda") is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(states["cuda"])


def save(bundle: dict[str, Any], path: str | Path) -> Path:
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        torch.save({**bundle, _COMPLETE: True}, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    return path


def resolve(location: str | Path) -> Path:
    """A checkpoint file, or the one inside a run directory."""
    path = Path(location).expanduser()
    if path.is_dir():
        path = path / FILENAME
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {location}")
    return path


def load(location: str | Path, device: str = "cpu") -> dict[str, Any]:
    path = resolve(location)
    bundle = torch.load(path, map_location=device, weights_only=False)
    if not bundle.get(_COMPLETE):
        raise ValueError(f"{path} is not a complete checkpoint")
    return bundle
