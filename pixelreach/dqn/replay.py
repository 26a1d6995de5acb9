"""Uniform replay memory that stores each observation once (Dopamine-style slots): uint8
frames, or float32 state vectors for a state observation.

Slot k holds frame s_k and the action / reward / terminated flag of the transition that leaves
it; its successor frame s_{k+1} is slot k+1. Frames are written in strict order, one slot per
frame, so frame number g (counted since construction) lives in slot g % n_slots. A slot is
``valid`` (sampleable) once its outgoing transition is known; the newest frame (pending, or the
last frame of a finished episode) never is. The original stored every state as a separate float
GPU clone, which is what ran out of memory at 512x512 frames.

Capacity: there are ``capacity + extra_slots`` frame slots but never more than ``capacity``
valid transitions (the oldest are evicted). Each episode costs one extra slot for its last
frame, so the memory holds exactly ``capacity`` transitions while the episodes in it average at
least ``capacity / extra_slots`` (≈10 by default) transitions; with shorter episodes it holds a
few fewer.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from pixelreach.budget import available_memory_bytes
from pixelreach.rl import arrays_state, load_arrays


def slots_for(capacity: int, extra_slots: int | None = None) -> int:
    """Frame slots for ``capacity`` transitions: one per episode's last frame, plus the pending
    frame (see the module docstring)."""
    margin = capacity // 10 + 2 if extra_slots is None else max(2, int(extra_slots))
    return capacity + margin


class ReplayMemory:
    """Circular replay of (s_t, a_t, r_t, s_{t+1}, terminated) with frames stored once."""

    def __init__(
        self,
        capacity: int,
        obs_shape: tuple[int, ...],
        rng: np.random.Generator,
        extra_slots: int | None = None,
        dtype: np.dtype | type = np.uint8,
    ) -> None:
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        self.capacity = int(capacity)
        self.n_slots = slots_for(self.capacity, extra_slots)
        self.obs_shape = tuple(int(d) for d in obs_shape)
        self.rng = rng
        frame_bytes = int(np.prod(self.obs_shape)) * np.dtype(dtype).itemsize
        needed = self.n_slots * frame_bytes
        available = available_memory_bytes()
        if available is not None and needed > available:
            warnings.warn(
                f"ReplayMemory needs {needed / 2**30:.2f} GiB for {self.n_slots} frames of "
                f"{self.obs_shape} but only {available / 2**30:.2f} GiB is available",
                UserWarning,
                stacklevel=2,
            )
        self.frames = np.zeros((self.n_slots, *self.obs_shape), dtype=dtype)
        self.action = np.zeros(self.n_slots, dtype=np.int64)
        self.reward = np.zeros(self.n_slots, dtype=np.float32)
        self.terminated = np.zeros(self.n_slots, dtype=bool)  # the target mask; truncation isn't
        self.episode = np.full(self.n_slots, -1, dtype=np.int64)
        self.valid = np.zeros(self.n_slots, dtype=bool)
        self._written = 0  # frames written so far; the next one goes to slot _written % n_slots
        self._evicted = 0  # every frame number below this was invalidated to respect capacity
        self._count = 0  # valid transitions
        self._episode_id = -1  # id of the current episode
        self._open = False  # the newest frame still waits for its outgoing transition

    def __len__(self) -> int:
        return self._count

    @property
    def nbytes(self) -> int:
        """Bytes held by all arrays (frames dominate: n_slots x frame bytes)."""
        arrays = (self.frames, self.action, self.reward, self.terminated, self.episode, self.valid)
        return sum(a.nbytes for a in arrays)

    def _write_frame(self, obs: np.ndarray) -> None:
        k = self._written % self.n_slots
        if self.valid[k]:  # the oldest transition leaves with its frame
            self.valid[k] = False
            self._count -= 1
        self.frames[k] = obs
        self.episode[k] = self._episode_id
        self._written += 1

    def add_first(self, obs: np.ndarray) -> None:
        """Start an episode with its reset observation (a fresh slot; the last one stays)."""
        self._episode_id += 1
        self._write_frame(obs)
        self._open = True

    def add(
        self,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Record the step from the pending frame: its transition becomes sampleable and
        ``next_obs`` becomes the new pending frame (or the episode's last frame)."""
        if not self._open:
            raise RuntimeError("ReplayMemory.add() before add_first() of this episode")
        k = (self._written - 1) % self.n_slots
        self.action[k] = action
        self.reward[k] = reward
        self.terminated[k] = bool(terminated)
        self.valid[k] = True
        self._count += 1
        self._write_frame(next_obs)
        self._open = not (terminated or truncated)
        # Evict the oldest transitions beyond capacity, in write order.
        while self._count > self.capacity:
            g = max(self._evicted, self._written - self.n_slots)
            j = g % self.n_slots
            if self.valid[j]:
                self.valid[j] = False
                self._count -= 1
            self._evicted = g + 1

    def _sample_valid(self, batch: int) -> np.ndarray:
        idx = np.flatnonzero(self.valid)
        if len(idx) < batch:
            raise ValueError(f"cannot sample {batch} transitions from {len(idx)}")
        return self.rng.choice(idx, size=batch, replace=False)

    def sample(self, batch: int) -> dict[str, np.ndarray]:
        """``batch`` distinct transitions, uniformly: obs/next_obs (B, *obs_shape),
        action (B,) int64, reward (B,) float32, terminated (B,) bool."""
        idx = self._sample_valid(batch)
        nxt = (idx + 1) % self.n_slots
        return {
            "obs": self.frames[idx],
            "action": self.action[idx],
            "reward": self.reward[idx],
            "next_obs": self.frames[nxt],
            "terminated": self.terminated[idx],
        }

    def sample_sequences(self, batch: int, seq_len: int) -> dict[str, np.ndarray]:
        """``batch`` runs of up to ``seq_len`` consecutive transitions of one episode each,
        ending at uniformly sampled distinct transitions.

        Returns frames (B, L+1, H, W, C) (obs = frames[:, :-1], next_obs = frames[:, 1:], both
        views, also returned), action / reward / terminated (B, L) and mask (B, L) bool, False on
        the left padding of runs that start less than L steps into the stored episode. Padded
        positions repeat the run's first frame and carry zero action/reward/terminated.
        """
        ends = self._sample_valid(batch)
        back = np.arange(seq_len - 1, -1, -1)
        idx = (ends[:, None] - back[None, :]) % self.n_slots  # (B, L), last column = ends
        same = self.valid[idx] & (self.episode[idx] == self.episode[ends][:, None])
        # Contiguous back from the end: the newest slot is never valid, so a run cannot wrap
        # around the write cursor into newer frames.
        mask = np.ascontiguousarray(np.logical_and.accumulate(same[:, ::-1], axis=1)[:, ::-1])
        first = seq_len - mask.sum(axis=1)
        idx = np.where(mask, idx, idx[np.arange(batch), first][:, None])
        frame_idx = np.concatenate([idx, ((ends + 1) % self.n_slots)[:, None]], axis=1)
        frames = self.frames[frame_idx]
        return {
            "frames": frames,
            "obs": frames[:, :-1],
            "next_obs": frames[:, 1:],
            "action": np.where(mask, self.action[idx], 0),
            "reward": np.where(mask, self.reward[idx], np.float32(0)),
            "terminated": mask & self.terminated[idx],
            "mask": mask,
        }

    _ARRAYS = ("frames", "action", "reward", "terminated", "episode", "valid")
    _SCALARS = ("_written", "_evicted", "_count", "_episode_id", "_open")

    def state_dict(self) -> dict[str, Any]:
        """A copy of everything (arrays as CPU tensors, cursor, counters), data only so that
        torch.load(weights_only=True) reads it; the rng belongs to the owner."""
        # Only the slots written so far: an early checkpoint stays small and quick to write.
        used = min(self._written, self.n_slots)
        state: dict[str, Any] = arrays_state(self, self._ARRAYS, used)
        state.update({name.lstrip("_"): getattr(self, name) for name in self._SCALARS})
        state["capacity"], state["n_slots"] = self.capacity, self.n_slots
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Load state_dict(); older bundles held numpy arrays, which load too."""
        fits = tuple(state["frames"].shape[1:]) == self.frames.shape[1:]
        fits = fits and str(state["frames"].dtype).removeprefix("torch.") == self.frames.dtype.name
        n_slots = state.get("n_slots", len(state["frames"]))  # older bundles kept every slot
        if state["capacity"] != self.capacity or n_slots != self.n_slots or not fits:
            raise ValueError(
                f"replay state for capacity {state['capacity']}, frames "
                f"{state['frames'].shape[1:]} does not fit capacity {self.capacity}, frames "
                f"{self.frames.shape[1:]}"
            )
        load_arrays(self, self._ARRAYS, state, len(state["frames"]), fill={"episode": -1})
        for name in self._SCALARS:
            setattr(self, name, type(getattr(self, name))(state[name.lstrip("_")]))
