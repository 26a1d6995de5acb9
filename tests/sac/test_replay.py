import numpy as np
import pytest
import torch

from pixelreach.sac.replay import ReplayBuffer


def filled(n: int, capacity: int = 5, seed: int = 0, discounts: bool = False) -> ReplayBuffer:
    buf = ReplayBuffer(capacity, (3,), (2,), np.random.default_rng(seed), discounts=discounts)
    for i in range(n):
        obs = np.full(3, i, np.float32)
        discount = 0.5**i if discounts else None
        buf.add(obs, np.full(2, -i, np.float32), float(i), obs + 0.5, i % 2 == 1, discount)
    return buf


def test_rows_hold_what_was_added():
    buf = filled(3)
    assert len(buf) == 3
    assert buf.obs[:3, 0].tolist() == [0, 1, 2] and buf.next_obs[2].tolist() == [2.5] * 3
    assert buf.action[1].tolist() == [-1, -1] and buf.reward[:3].tolist() == [0, 1, 2]
    assert buf.terminated[:3].tolist() == [False, True, False]


def test_ring_overwrites_the_oldest():
    buf = filled(7)  # capacity 5: transitions 5 and 6 replace 0 and 1
    assert len(buf) == 5
    assert buf.obs[:, 0].tolist() == [5, 6, 2, 3, 4]


def test_sampling_is_uniform_over_stored_rows_and_follows_the_generator():
    buf = filled(7)
    batch = buf.sample(20_000)
    assert batch["obs"].shape == (20_000, 3) and batch["action"].shape == (20_000, 2)
    assert batch["obs"].dtype == batch["action"].dtype == batch["reward"].dtype == np.float32
    assert batch["terminated"].dtype == bool
    counts = np.bincount(batch["reward"].astype(int), minlength=7)
    assert counts[:2].sum() == 0  # overwritten rows are gone
    assert counts[2:] / 20_000 == pytest.approx([0.2] * 5, abs=0.015)
    assert np.array_equal(batch["next_obs"], batch["obs"] + 0.5)  # rows stay whole
    again = filled(7).sample(20_000)
    assert all(np.array_equal(batch[k], again[k]) for k in batch)


def test_empty_buffer_refuses_to_sample():
    with pytest.raises(ValueError, match="empty"):
        filled(0).sample(1)


def test_state_dict_holds_only_the_rows_used_as_tensors():
    state = filled(3, capacity=100).state_dict()
    assert state["obs"].shape == (3, 3) and state["reward"].shape == (3,)
    assert all(isinstance(state[k], torch.Tensor) for k in filled(0).arrays)
    assert (state["capacity"], state["cursor"], state["size"]) == (100, 3, 3)


@pytest.mark.parametrize("discounts", [False, True])
@pytest.mark.parametrize("n", [0, 3, 7])
def test_round_trip_continues_identically(n, discounts):
    src = filled(n, discounts=discounts)
    dst = filled(4, seed=0, discounts=discounts)  # stale rows must not survive the load
    dst.load_state_dict(src.state_dict())
    assert ("discount" in src.arrays) == discounts
    for name in src.arrays:
        assert np.array_equal(getattr(src, name), getattr(dst, name))
    assert len(dst) == len(src)
    for buf in (src, dst):
        buf.add(np.ones(3), np.ones(2), 9.0, np.ones(3), False, 0.25 if discounts else None)
    assert np.array_equal(src.obs, dst.obs) and len(src) == len(dst)


def test_state_dict_is_a_copy():
    buf = filled(3)
    state = buf.state_dict()
    buf.obs[0] = 42
    assert state["obs"][0, 0].item() == 0


def test_load_refuses_a_different_shape_or_capacity():
    state = filled(3).state_dict()
    with pytest.raises(ValueError, match="does not fit"):
        ReplayBuffer(6, (3,), (2,), np.random.default_rng()).load_state_dict(state)
    with pytest.raises(ValueError, match="does not fit"):
        ReplayBuffer(5, (4,), (2,), np.random.default_rng()).load_state_dict(state)


def test_rows_carry_a_discount_exactly_when_the_buffer_keeps_them():
    buf = filled(3, discounts=True)
    assert buf.discount[:3].tolist() == [1.0, 0.5, 0.25]
    assert buf.sample(8)["discount"].dtype == np.float32
    with pytest.raises(ValueError, match="discount is given exactly when"):
        buf.add(np.ones(3), np.ones(2), 1.0, np.ones(3), False)
    with pytest.raises(ValueError, match="discount is given exactly when"):
        filled(1).add(np.ones(3), np.ones(2), 1.0, np.ones(3), False, 0.5)


def test_load_refuses_rows_with_discounts_into_a_buffer_without():
    with pytest.raises(ValueError, match="per-row discounts"):
        filled(0).load_state_dict(filled(2, discounts=True).state_dict())
    with pytest.raises(ValueError, match="per-row discounts"):
        filled(0, discounts=True).load_state_dict(filled(2).state_dict())
