"""SAC's and TD3's use of the shared replay (rl/replay.py with rows): each state stored once,
rows drawn uniformly in write order, the oldest evicted first, and exact checkpoints."""

import numpy as np
import pytest
import torch

from pixelreach.rl.replay import ReplayMemory
from pixelreach.rl.stacks import row_batch


def make(capacity: int = 5, seed: int = 0, window: int = 1) -> ReplayMemory:
    return ReplayMemory(
        capacity,
        (3,),
        np.random.default_rng(seed),
        dtype=np.float32,
        action_shape=(2,),
        action_dtype=np.float32,
        reward_dtype=np.float64,
        rows=True,
        window=window,
    )


def filled(n: int, capacity: int = 5, seed: int = 0, window: int = 1, end: bool = True):
    """One episode of n steps from states 0, 1, …, n (state i is i in every coordinate),
    reward i and action -i at step i; truncated at its end unless ``end`` is False."""
    buf = make(capacity, seed, window)
    buf.add_first(np.zeros(3, np.float32))
    for i in range(n):
        last = end and i == n - 1
        buf.add(np.full(2, -i, np.float32), float(i), np.full(3, i + 1, np.float32), False, last)
    return buf


def batch(buf: ReplayMemory, size: int, n_step: int = 1, gamma: float = 0.5):
    return row_batch(buf, size, 1, n_step, gamma)


def test_rows_hold_what_was_added():
    buf = filled(3)
    assert len(buf) == 3
    b = batch(buf, 64)
    assert np.array_equal(b["next_obs"], b["obs"] + 1)  # s' is the next slot's state
    assert np.array_equal(b["action"][:, 0], -b["obs"][:, 0]) and np.array_equal(
        b["reward"], b["obs"][:, 0]
    )
    assert b["obs"].dtype == b["action"].dtype == b["reward"].dtype == np.float32
    assert b["terminated"].dtype == bool and not b["terminated"].any()
    assert buf.frames.shape == (buf.n_slots, 3)  # one slot per state, not a row's (s, s') pair


def test_once_wrapped_it_holds_exactly_the_newest_capacity_rows():
    buf = filled(7)  # capacity 5: steps 0 and 1 leave first
    assert len(buf) == 5
    seen = np.unique(batch(buf, 2_000)["reward"]).tolist()
    assert seen == [2, 3, 4, 5, 6]


def test_waiting_n_step_steps_do_not_count_against_capacity():
    buf = filled(12, window=3, end=False)  # mid-episode: the last 2 steps wait for their rows
    assert len(buf) == 5 and len(buf._waiting) == 2
    rows = np.unique(batch(buf, 2_000, n_step=3)["obs"][:, 0]).tolist()
    assert rows == [5, 6, 7, 8, 9]  # the newest 5 complete windows
    buf.add_first(np.zeros(3, np.float32))  # the open episode ends there: its rows are released
    assert len(buf) == 5 and not buf._waiting
    assert np.unique(batch(buf, 2_000, n_step=3)["obs"][:, 0]).tolist() == [7, 8, 9, 10, 11]


def test_sampling_is_uniform_over_held_rows_and_follows_the_generator():
    b = batch(filled(7), 20_000)
    counts = np.bincount(b["reward"].astype(int), minlength=7)
    assert counts[:2].sum() == 0  # evicted rows are gone
    assert counts[2:] / 20_000 == pytest.approx([0.2] * 5, abs=0.015)
    again = batch(filled(7), 20_000)
    assert all(np.array_equal(b[k], again[k]) for k in b)


def test_an_empty_replay_refuses_to_sample():
    with pytest.raises(ValueError, match="empty"):
        filled(0, end=False).sample_rows(1)


def test_state_dict_holds_only_the_slots_used_as_tensors():
    state = filled(3, capacity=100).state_dict()
    assert state["frames"].shape == (4, 3) and state["reward"].shape == (4,)
    assert state["order"].shape == (3,)
    assert all(isinstance(state[k], torch.Tensor) for k in ("frames", "action", "order"))
    assert (state["capacity"], state["rows"], state["window"]) == (100, 3, 1)


@pytest.mark.parametrize("window", [1, 3])
@pytest.mark.parametrize("n", [0, 3, 7])
def test_round_trip_continues_identically(n, window):
    src = filled(n, window=window, end=False)
    dst = filled(4, seed=0, window=window)  # stale slots must not survive the load
    dst.load_state_dict(src.state_dict())
    dst.rng.bit_generator.state = src.rng.bit_generator.state
    for name in ("frames", "action", "reward", "terminated", "episode", "valid", "order"):
        assert np.array_equal(getattr(src, name), getattr(dst, name)), name
    assert len(dst) == len(src) and dst._waiting == src._waiting
    for buf in (src, dst):
        buf.add(np.ones(2, np.float32), 9.0, np.full(3, 9, np.float32), False, True)
    a, b = batch(src, 32, window), batch(dst, 32, window)
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_state_dict_is_a_copy():
    buf = filled(3)
    state = buf.state_dict()
    buf.frames[0] = 42
    assert state["frames"][0, 0].item() == 0


def test_load_refuses_a_different_shape_capacity_or_window():
    state = filled(3).state_dict()
    with pytest.raises(ValueError, match="does not fit"):
        make(6).load_state_dict(state)
    with pytest.raises(ValueError, match="does not fit"):
        make(5, window=3).load_state_dict(state)
    other = ReplayMemory(5, (4,), np.random.default_rng(), dtype=np.float32, rows=True)
    with pytest.raises(ValueError, match="does not fit"):
        other.load_state_dict(state)


def test_the_stack_replay_of_before_is_refused_in_one_line():
    old = {"obs": torch.zeros(3, 3), "next_obs": torch.zeros(3, 3), "capacity": 5, "size": 3}
    with pytest.raises(ValueError, match="start the run afresh") as err:
        make().load_state_dict(old)
    assert "\n" not in str(err.value)
