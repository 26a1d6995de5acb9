"""Frozen reference: the DQN's slot replay and its sampling as they were before issue 38 (main
at 72e26f0). Test code only: the shared replay must give the DQN the same draws and batches.
"""

from __future__ import annotations

import numpy as np

from pixelreach.rl.frames import stack_frames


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


def frame_numbers(replay: ReplayMemory, slots: np.ndarray) -> np.ndarray:
    """The frame number (counted since construction) that each slot holds now."""
    newest = replay._written - 1
    return newest - (newest - np.asarray(slots)) % replay.n_slots


def stack_slots(replay: ReplayMemory, slots: np.ndarray, k: int) -> np.ndarray:
    """(B, k) slot indices of the k frames ending at ``slots``, oldest first.

    A stack never leaves its episode: before the episode's first frame that frame is repeated.
    Where the frames before it are already overwritten (only the oldest k - 1 transitions of a
    wrapped memory), the oldest frame still held is repeated the same way.
    """
    slots = np.asarray(slots)
    oldest = max(0, replay._written - replay.n_slots)
    episode = replay.episode[slots]
    cur, g = slots.copy(), frame_numbers(replay, slots)
    columns = [cur]
    for _ in range(k - 1):
        prev = (cur - 1) % replay.n_slots
        ok = (g - 1 >= oldest) & (replay.episode[prev] == episode)
        cur, g = np.where(ok, prev, cur), np.where(ok, g - 1, g)
        columns.append(cur)
    return np.stack(columns[::-1], axis=1)


def n_step_returns(
    replay: ReplayMemory, slots: np.ndarray, n: int, gamma: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """For valid transition slots: (return, discount, bootstrap slot, terminated).

    return = Σ_{i<m} γ^i r_{t+i} over the m ≤ n transitions stored before the episode ends;
    the target is return + discount · max_a Q(bootstrap frame, a), with discount γ^m, or 0
    when the episode terminated inside the m steps. Truncated episodes (and the still-open
    one) bootstrap from their last stored frame with γ^m.
    """
    ns = replay.n_slots
    cur = np.asarray(slots).copy()
    active = np.ones(len(cur), dtype=bool)
    ret = np.zeros(len(cur))
    power = np.ones(len(cur))  # γ^m for the transition at cur
    discount = np.zeros(len(cur))
    terminated = np.zeros(len(cur), dtype=bool)
    boot = (cur + 1) % ns
    for m in range(n):
        ret += np.where(active, power * replay.reward[cur], 0.0)
        term = replay.terminated[cur]
        boot = np.where(active, (cur + 1) % ns, boot)
        discount = np.where(active, np.where(term, 0.0, power * gamma), discount)
        terminated = np.where(active, term, terminated)
        if m == n - 1:
            break
        nxt = (cur + 1) % ns
        # A valid successor slot is the same episode's next transition; the episode's last
        # frame (and the pending frame) is never valid, which is where the walk stops.
        active &= ~term & replay.valid[nxt] & (replay.episode[nxt] == replay.episode[cur])
        cur = np.where(active, nxt, cur)
        power = power * gamma
    return ret.astype(np.float32), discount.astype(np.float32), boot, terminated


def build_batch(
    replay: ReplayMemory, slots: np.ndarray, frame_stack: int, n_step: int, gamma: float
) -> dict[str, np.ndarray]:
    """ReplayMemory.sample's keys for the given transition slots, with stacked frames and
    n-step rewards, plus ``discount`` (B,) float32, the bootstrap factor (0 when terminated)."""
    reward, discount, boot, terminated = n_step_returns(replay, slots, n_step, gamma)
    if frame_stack == 1:
        obs, next_obs = replay.frames[slots], replay.frames[boot]
    else:
        obs = stack_frames(replay.frames[stack_slots(replay, slots, frame_stack)])
        next_obs = stack_frames(replay.frames[stack_slots(replay, boot, frame_stack)])
    return {
        "obs": obs,
        "action": replay.action[slots],
        "reward": reward,
        "next_obs": next_obs,
        "terminated": terminated,
        "discount": discount,
    }
