"""Frame stacks, n-step returns and sequences, built at sampling time from a replay's
once-stored slots (rl/replay.py's ReplayMemory, the ``replay`` argument of every function).

Slot k holds frame s_k and the transition leaving it; its successor is slot k + 1. Nothing here
is stored: a stack is k slot indices walked backwards inside one episode, an n-step return the
rewards of up to n slots walked forwards, stopping at the episode's end.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pixelreach.rl.frames import stack_frames


def frame_numbers(replay: Any, slots: np.ndarray) -> np.ndarray:
    """The frame number (counted since construction) that each slot holds now."""
    newest = replay._written - 1
    return newest - (newest - np.asarray(slots)) % replay.n_slots


def stack_slots(replay: Any, slots: np.ndarray, k: int) -> np.ndarray:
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


def stacks_at(replay: Any, slots: np.ndarray, k: int) -> np.ndarray:
    """The observations the networks read at ``slots``: the frames, or with k > 1 their stacks
    (B, H, W, k·C), oldest frame first, as the agents act on them (rl/frames.FrameStack)."""
    if k == 1:
        return replay.frames[slots]
    return stack_frames(replay.frames[stack_slots(replay, slots, k)])


def discount_powers(gamma: float, n: int, by_pow: bool) -> np.ndarray:
    """γ^0 … γ^n as float64: by Python's pow (SAC's and TD3's), or by repeated multiplication
    (the DQN's). The two differ in the last bit for some m (0.99**3, 0.98**5); each agent
    keeps its own, so that its seeded figures stay."""
    if by_pow:
        return np.array([gamma**m for m in range(n + 1)], dtype=np.float64)
    powers = [1.0]
    for _ in range(n):
        powers.append(float(np.float64(powers[-1]) * np.float64(gamma)))
    return np.array(powers, dtype=np.float64)


def n_step_returns(
    replay: Any, slots: np.ndarray, n: int, powers: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """For valid transition slots: (return, discount, bootstrap slot, terminated).

    return = Σ_{i<m} γ^i r_{t+i}, summed in float64 oldest first, over the m ≤ n transitions
    stored before the episode ends (or the open episode's newest step); discount = γ^m, with
    γ^i = powers[i]. A terminated window does not bootstrap (the caller masks it); truncated
    episodes, the still-open one and those left unfinished bootstrap from their last frame.
    """
    ns = replay.n_slots
    cur = np.asarray(slots).copy()
    active = np.ones(len(cur), dtype=bool)
    ret = np.zeros(len(cur))
    discount = np.zeros(len(cur))
    terminated = np.zeros(len(cur), dtype=bool)
    boot = (cur + 1) % ns
    for m in range(n):
        reward = replay.reward[cur].astype(np.float64)  # float32-stored rewards exactly
        ret += np.where(active, powers[m] * reward, 0.0)
        term = replay.terminated[cur]
        boot = np.where(active, (cur + 1) % ns, boot)
        discount = np.where(active, powers[m + 1], discount)
        terminated = np.where(active, term, terminated)
        if m == n - 1:
            break
        nxt = (cur + 1) % ns
        # A valid successor slot is the same episode's next transition; the episode's last
        # frame (and the pending frame) is never valid, which is where the walk stops.
        active &= ~term & replay.valid[nxt] & (replay.episode[nxt] == replay.episode[cur])
        cur = np.where(active, nxt, cur)
    return ret.astype(np.float32), discount.astype(np.float32), boot, terminated


def row_batch(
    replay: Any,
    batch: int,
    frame_stack: int,
    n_step: int,
    gamma: float,
    slots: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """SAC's and TD3's batch: ``batch`` rows (replay.sample_rows) as obs / next_obs (stacks
    with frame_stack > 1), action, reward (B,) float32, terminated (B,) bool, and with
    n_step > 1 discount (B,) float32, each row's γ^m. ``slots``: these rows' slots instead of
    a draw (``batch`` is then ignored)."""
    slots = replay.sample_rows(batch) if slots is None else np.asarray(slots)
    if n_step == 1:
        reward = replay.reward[slots].astype(np.float32)
        terminated, boot = replay.terminated[slots], (slots + 1) % replay.n_slots
    else:
        powers = discount_powers(gamma, n_step, by_pow=True)
        reward, discount, boot, terminated = n_step_returns(replay, slots, n_step, powers)
    out = {
        "obs": stacks_at(replay, slots, frame_stack),
        "action": replay.action[slots],
        "reward": reward,
        "next_obs": stacks_at(replay, boot, frame_stack),
        "terminated": terminated,
    }
    if n_step > 1:
        out["discount"] = discount
    return out


def sequences(replay: Any, ends: np.ndarray, seq_len: int) -> dict[str, np.ndarray]:
    """Runs of up to ``seq_len`` consecutive transitions of one episode each, ending at the
    valid slots ``ends`` (B,).

    Returns frames (B, L+1, H, W, C) (obs = frames[:, :-1], next_obs = frames[:, 1:], both
    views, also returned), action / reward / terminated (B, L) and mask (B, L) bool, False on
    the left padding of runs that start less than L steps into the stored episode. Padded
    positions repeat the run's first frame and carry zero action/reward/terminated.
    """
    batch, ns = len(ends), replay.n_slots
    back = np.arange(seq_len - 1, -1, -1)
    idx = (ends[:, None] - back[None, :]) % ns  # (B, L), last column = ends
    same = replay.valid[idx] & (replay.episode[idx] == replay.episode[ends][:, None])
    # Contiguous back from the end: the newest slot is never valid, so a run cannot wrap
    # around the write cursor into newer frames.
    mask = np.ascontiguousarray(np.logical_and.accumulate(same[:, ::-1], axis=1)[:, ::-1])
    first = seq_len - mask.sum(axis=1)
    idx = np.where(mask, idx, idx[np.arange(batch), first][:, None])
    frame_idx = np.concatenate([idx, ((ends + 1) % ns)[:, None]], axis=1)
    frames = replay.frames[frame_idx]
    return {
        "frames": frames,
        "obs": frames[:, :-1],
        "next_obs": frames[:, 1:],
        "action": np.where(mask, replay.action[idx], 0),
        "reward": np.where(mask, replay.reward[idx], np.float32(0)),
        "terminated": mask & replay.terminated[idx],
        "mask": mask,
    }
