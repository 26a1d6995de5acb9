"""The replay every agent shares: each observation stored once, in a frame slot (Dopamine's
layout); frame stacks and n-step returns are read from the slots when sampling (rl/stacks.py).

Slots. Slot k holds frame s_k and the action / reward / terminated flag of the transition that
leaves it; its successor frame s_{k+1} is slot k + 1. Frames are written in strict order, one
slot per frame, so frame number g (counted since construction) lives in slot g % n_slots. An
episode's last frame, and the pending frame of the open episode, have no outgoing transition.

Sampleable. A transition is ``valid`` once its step is observed; the DQN draws distinct valid
slots. With ``rows`` (SAC, TD3) each transition also becomes a row, drawn uniformly with
replacement by its place in write order, and with ``window`` n > 1 only once its n-step window
is complete: when the step n - 1 later is observed, or when its episode ends (terminated,
truncated, or left unfinished by the next add_first), then every waiting row, oldest first.

Eviction. The oldest transition (in write order) leaves first, and only to keep ``capacity``:
once ``capacity`` transitions are held (with ``rows``, sampleable rows; the at most window - 1
steps still waiting for their window are kept besides) each new one evicts the oldest, so a
wrapped replay holds exactly ``capacity``. Each episode also keeps one slot for its last frame:
there are ``capacity + extra_slots`` slots (+ window - 1 with rows), enough while the episodes
held average at least capacity / extra_slots steps (10 by default). Where they are shorter, the
next frame would overwrite a transition still within capacity; the ring grows by a tenth
instead (_grow, kept in checkpoints), so the count stays exact and the footprint's estimate
(rl/replay_size.py) is exceeded only then.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from pixelreach.budget import available_memory_bytes
from pixelreach.rl import arrays_state, load_arrays
from pixelreach.rl.replay_size import slots_for
from pixelreach.rl.stacks import sequences


class ReplayMemory:
    """Circular replay of (s_t, a_t, r_t, s_{t+1}, terminated) with frames stored once."""

    def __init__(
        self,
        capacity: int,
        obs_shape: tuple[int, ...],
        rng: np.random.Generator,
        extra_slots: int | None = None,
        dtype: np.dtype | type = np.uint8,
        *,
        action_shape: tuple[int, ...] = (),
        action_dtype: np.dtype | type = np.int64,
        reward_dtype: np.dtype | type = np.float32,
        rows: bool = False,
        window: int = 1,
    ) -> None:
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        self.capacity = int(capacity)
        # with rows, up to window - 1 steps wait besides the capacity rows (one slot each)
        self.n_slots = slots_for(self.capacity, extra_slots) + (int(window) - 1 if rows else 0)
        self._base_slots = self.n_slots  # _grow adds more where episodes are short
        self.obs_shape = tuple(int(d) for d in obs_shape)
        self.rng = rng  # shared with the owner, who also saves its state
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
        self.action = np.zeros((self.n_slots, *action_shape), dtype=action_dtype)
        # float64 keeps the rewards as given, where an n-step sum must see them unrounded
        self.reward = np.zeros(self.n_slots, dtype=reward_dtype)
        self.terminated = np.zeros(self.n_slots, dtype=bool)  # the target mask; truncation isn't
        self.episode = np.full(self.n_slots, -1, dtype=np.int64)
        self.valid = np.zeros(self.n_slots, dtype=bool)
        self._written = 0  # frames written so far; the next one goes to slot _written % n_slots
        self._evicted = 0  # every frame number below this was invalidated to respect capacity
        self._count = 0  # valid transitions
        self._episode_id = -1  # id of the current episode
        self._open = False  # the newest frame still waits for its outgoing transition
        self.rows, self.window = bool(rows), int(window)
        if self.rows:
            self.order = np.zeros(self.capacity, dtype=np.int64)  # row r's slot: order[r % cap]
            self._rows = 0  # rows made sampleable so far
            self._ready = 0  # sampleable rows held: the newest _ready of them
            self._waiting: list[int] = []  # slots of the open episode whose window is not full

    def __len__(self) -> int:
        """Transitions that can be sampled: rows with ``rows``, else valid transitions."""
        return self._ready if self.rows else self._count

    @property
    def open(self) -> bool:
        """Whether an episode is open: its newest frame waits for an add()."""
        return self._open

    @property
    def nbytes(self) -> int:
        """Bytes held by all arrays (frames dominate: n_slots x frame bytes)."""
        names = self._ARRAYS + (("order",) if self.rows else ())
        return sum(getattr(self, name).nbytes for name in names)

    def _invalidate(self, k: int) -> None:
        """Slot k's transition leaves the replay (overwritten or evicted)."""
        self.valid[k] = False
        self._count -= 1
        if self.rows:
            if self._waiting and self._waiting[0] == k:  # only when capacity < window
                self._waiting.pop(0)
            else:
                self._ready -= 1

    def _write_frame(self, obs: np.ndarray) -> None:
        k = self._written % self.n_slots
        if self.valid[k] and len(self) <= self.capacity:
            # The oldest transition held would leave with its frame although the replay holds
            # no more than capacity: the episodes held are too short for the slots (each keeps
            # one for its last frame). More slots keep it at exactly capacity.
            self._grow()
            k = self._written % self.n_slots
        if self.valid[k]:  # the oldest transition leaves with its frame (evicted)
            self._invalidate(k)
        self.frames[k] = obs
        self.episode[k] = self._episode_id
        self._written += 1

    def _grow(self) -> None:
        """A tenth more slots (at least 2), every frame held kept at its frame number's new
        slot g % n_slots; the rows' and waiting steps' slots follow."""
        old_n, new_n = self.n_slots, self.n_slots + max(2, self.n_slots // 10)
        held = np.arange(max(0, self._written - old_n), self._written)
        self._resize(new_n, held % old_n, held % new_n)

    def _resize(self, new_n: int, src: np.ndarray, dst: np.ndarray) -> None:
        """new_n slots, slot src[i]'s contents moved to dst[i]; the rest empty."""
        for name in self._ARRAYS:
            old = getattr(self, name)
            new = np.full((new_n, *old.shape[1:]), -1 if name == "episode" else 0, old.dtype)
            for part in np.array_split(np.arange(len(src)), max(1, len(src) // 4096)):
                new[dst[part]] = old[src[part]]  # in parts: no full-size temporary copy
            setattr(self, name, new)
        remap = np.zeros(self.n_slots, dtype=np.int64)
        remap[src] = dst
        if self.rows:
            self.order = remap[self.order]
            self._waiting = [int(remap[k]) for k in self._waiting]
        self.n_slots = new_n
        self._moved(src, dst)

    def _moved(self, src: np.ndarray, dst: np.ndarray) -> None:
        """Hook for subclasses keeping per-slot state: slot src[i] is now dst[i]."""

    def _release(self, n: int) -> None:
        """The ``n`` oldest waiting transitions become rows, in write order."""
        for k in self._waiting[:n]:
            self.order[self._rows % self.capacity] = k
            self._rows += 1
            self._ready += 1
        del self._waiting[:n]

    def add_first(self, obs: np.ndarray) -> None:
        """Start an episode with its reset observation (a fresh slot; the last one stays). An
        episode left open ends where it stopped: its waiting rows are released as truncated."""
        if self.rows:
            self._release(len(self._waiting))
            self._evict()
        self._episode_id += 1
        self._write_frame(obs)
        self._open = True

    def add(
        self,
        action: Any,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Record the step from the pending frame: its transition becomes valid and
        ``next_obs`` becomes the new pending frame (or the episode's last frame)."""
        if not self._open:
            raise RuntimeError("ReplayMemory.add() before add_first() of this episode")
        k = (self._written - 1) % self.n_slots
        self.action[k] = action
        self.reward[k] = reward
        self.terminated[k] = bool(terminated)
        self.valid[k] = True
        self._count += 1
        self._open = not (terminated or truncated)
        if self.rows:
            self._waiting.append(k)
            if not self._open:
                self._release(len(self._waiting))
            elif len(self._waiting) >= self.window:
                self._release(len(self._waiting) - self.window + 1)
        self._write_frame(next_obs)
        self._evict()

    def _evict(self) -> None:
        """Evict the oldest transitions (in write order) while more than ``capacity`` are held:
        valid transitions, or with ``rows`` sampleable rows (the steps still waiting for their
        n-step window are kept besides, in the window - 1 extra slots)."""
        while len(self) > self.capacity:
            g = max(self._evicted, self._written - self.n_slots)
            j = g % self.n_slots
            if self.valid[j]:
                self._invalidate(j)
            self._evicted = g + 1

    def _sample_valid(self, batch: int) -> np.ndarray:
        """``batch`` distinct valid slots, uniformly (the DQN's draw)."""
        idx = np.flatnonzero(self.valid)
        if len(idx) < batch:
            raise ValueError(f"cannot sample {batch} transitions from {len(idx)}")
        return self.rng.choice(idx, size=batch, replace=False)

    def sample_rows(self, batch: int) -> np.ndarray:
        """The slots of ``batch`` rows drawn uniformly with replacement (SAC's and TD3's draw):
        row i of those held is the i-th oldest, so until the replay wraps, draw i is the i-th
        row written."""
        if not self._ready:
            raise ValueError("cannot sample from an empty replay")
        i = self.rng.integers(0, self._ready, size=batch)
        return self.order[(self._rows - self._ready + i) % self.capacity]

    def row_slots(self) -> np.ndarray:
        """The slots of every row held, oldest first."""
        return self.order[(self._rows - self._ready + np.arange(self._ready)) % self.capacity]

    def sample(self, batch: int) -> dict[str, np.ndarray]:
        """``batch`` distinct transitions, uniformly: obs/next_obs (B, *obs_shape),
        action (B, *action_shape), reward (B,) float32, terminated (B,) bool."""
        idx = self._sample_valid(batch)
        nxt = (idx + 1) % self.n_slots
        return {
            "obs": self.frames[idx],
            "action": self.action[idx],
            "reward": self.reward[idx].astype(np.float32, copy=False),
            "next_obs": self.frames[nxt],
            "terminated": self.terminated[idx],
        }

    def sample_sequences(self, batch: int, seq_len: int) -> dict[str, np.ndarray]:
        """``batch`` runs of up to ``seq_len`` consecutive transitions of one episode each,
        ending at uniformly sampled distinct transitions (rl/stacks.py's sequences)."""
        return sequences(self, self._sample_valid(batch), seq_len)

    _ARRAYS = ("frames", "action", "reward", "terminated", "episode", "valid")
    _SCALARS = ("_written", "_evicted", "_count", "_episode_id", "_open")
    _ROW_SCALARS = ("_rows", "_ready")

    def state_dict(self) -> dict[str, Any]:
        """A copy of everything (arrays as CPU tensors, cursor, counters), data only so that
        torch.load(weights_only=True) reads it; the rng belongs to the owner."""
        # Only the slots written so far: an early checkpoint stays small and quick to write.
        used = min(self._written, self.n_slots)
        state: dict[str, Any] = arrays_state(self, self._ARRAYS, used)
        state.update({name.lstrip("_"): getattr(self, name) for name in self._SCALARS})
        state["capacity"], state["n_slots"] = self.capacity, self.n_slots
        if self.rows:
            state |= arrays_state(self, ("order",), min(self._rows, self.capacity))
            state.update({name.lstrip("_"): getattr(self, name) for name in self._ROW_SCALARS})
            state["waiting"], state["window"] = list(self._waiting), self.window
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Load state_dict(); older bundles held numpy arrays, which load too."""
        if "frames" not in state:
            raise ValueError(
                "a replay state of the stack replay SAC and TD3 kept before issue 38 cannot "
                "load into the slot replay: start the run afresh"
            )
        fits = tuple(state["frames"].shape[1:]) == self.frames.shape[1:]
        fits = fits and str(state["frames"].dtype).removeprefix("torch.") == self.frames.dtype.name
        fits = fits and tuple(state["action"].shape[1:]) == self.action.shape[1:]
        n_slots = int(state.get("n_slots", len(state["frames"])))  # older bundles: every slot
        if state["capacity"] != self.capacity or n_slots < self._base_slots or not fits:
            raise ValueError(
                f"replay state for capacity {state['capacity']}, frames "
                f"{tuple(state['frames'].shape[1:])}, actions {tuple(state['action'].shape[1:])} "
                f"does not fit capacity {self.capacity}, frames {self.frames.shape[1:]}, "
                f"actions {self.action.shape[1:]}"
            )
        if ("order" in state) != self.rows or state.get("window", 1) != self.window:
            raise ValueError(
                f"a replay state of rows {'order' in state}, window {state.get('window', 1)} "
                f"does not fit rows {self.rows}, window {self.window}"
            )
        if n_slots != self.n_slots:  # the saved ring had grown (see _write_frame)
            self._resize(n_slots, np.zeros(0, np.int64), np.zeros(0, np.int64))
        load_arrays(self, self._ARRAYS, state, len(state["frames"]), fill={"episode": -1})
        for name in self._SCALARS:
            setattr(self, name, type(getattr(self, name))(state[name.lstrip("_")]))
        if self.rows:
            load_arrays(self, ("order",), state, len(state["order"]))
            for name in self._ROW_SCALARS:
                setattr(self, name, int(state[name.lstrip("_")]))
            self._waiting = [int(k) for k in state["waiting"]]
