"""The replay's size before it exists: its frame slots for a capacity, and the bytes a
ReplayMemory of given shapes will hold (the footprints' estimate, checked equal to the real
one in tests/rl/test_footprint.py). The slot layout is rl/replay.py's."""

from __future__ import annotations

import math

import numpy as np


def slots_for(capacity: int, extra_slots: int | None = None) -> int:
    """Frame slots for ``capacity`` transitions: one per episode's last frame, plus the pending
    frame (see the module docstring)."""
    margin = capacity // 10 + 2 if extra_slots is None else max(2, int(extra_slots))
    return capacity + margin


def replay_nbytes(
    capacity: int,
    obs_shape: tuple[int, ...],
    dtype: np.dtype | type = np.uint8,
    *,
    action_shape: tuple[int, ...] = (),
    action_dtype: np.dtype | type = np.int64,
    reward_dtype: np.dtype | type = np.float32,
    rows: bool = False,
    window: int = 1,
    extra_slots: int | None = None,
) -> int:
    """ReplayMemory(...).nbytes for these arguments, without allocating it (the footprints'
    estimate): per slot the frame, action, reward, episode id (int64), terminated and valid
    flags; with ``rows`` each row's slot (int64)."""
    n_slots = slots_for(capacity, extra_slots) + (int(window) - 1 if rows else 0)
    slot = (
        math.prod(obs_shape) * np.dtype(dtype).itemsize
        + math.prod(action_shape) * np.dtype(action_dtype).itemsize
        + np.dtype(reward_dtype).itemsize
        + 8  # episode id
        + 2  # terminated, valid
    )
    return n_slots * slot + (capacity * 8 if rows else 0)
