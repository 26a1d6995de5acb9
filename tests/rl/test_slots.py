import numpy as np
import pytest

from pixelreach.dqn.per import PrioritizedReplay
from pixelreach.rl import replay as replay_module
from pixelreach.rl.replay import ReplayMemory

SHAPE = (4, 4, 3)


def frame(ep: int, t: int, final: bool = False) -> np.ndarray:
    """A frame that names itself: episode id, step index and a final-frame flag in pixel 0."""
    f = np.zeros(SHAPE, np.uint8)
    f[0, 0] = (ep % 256, t % 256, int(final))
    f[1:, 1:] = (7 * ep + t) % 256  # some bulk so frames differ everywhere
    return f


def decode(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    px = frames[..., 0, 0, :].astype(int)
    return px[..., 0], px[..., 1], px[..., 2]


def fill(memory: ReplayMemory, lengths, first_ep: int = 0, truncate_every: int = 2):
    """Episodes of the given lengths, ending terminated or truncated; returns the ground truth
    (ep, t, action, reward, terminated) of every transition, in order."""
    truth = []
    for i, length in enumerate(lengths):
        ep = first_ep + i
        memory.add_first(frame(ep, 0))
        for t in range(length):
            last = t == length - 1
            terminated = last and i % truncate_every != 0
            truncated = last and not terminated
            action, reward = (ep + t) % 3, float(t) + 0.25
            memory.add(action, reward, frame(ep, t + 1, final=last), terminated, truncated)
            truth.append((ep, t, action, reward, terminated))
    return truth


def all_transitions(memory: ReplayMemory) -> dict[str, np.ndarray]:
    return memory.sample(len(memory))  # without replacement: every valid transition once


def test_storage_is_uint8_and_each_frame_is_stored_once():
    memory = ReplayMemory(100, (64, 64, 3), np.random.default_rng(0))
    frame_bytes = 64 * 64 * 3
    assert memory.frames.dtype == np.uint8
    assert memory.frames.shape == (memory.n_slots, 64, 64, 3)
    assert memory.capacity < memory.n_slots <= 1.15 * memory.capacity
    assert memory.frames.nbytes == memory.n_slots * frame_bytes
    assert memory.nbytes < 1.01 * memory.n_slots * frame_bytes  # metadata is negligible
    small = ReplayMemory(50, SHAPE, np.random.default_rng(0))
    fill(small, [10, 10])
    ep, t, _ = decode(small.frames)
    seen = list(zip(ep[small.episode >= 0], t[small.episode >= 0], strict=True))
    assert len(seen) == 22 == len(set(seen))  # 2 x (10 transitions + 1 final frame), no copies


def test_sampled_transitions_are_s_a_r_next_s():
    memory = ReplayMemory(40, SHAPE, np.random.default_rng(1))
    truth = {(e, t): (a, r, d) for e, t, a, r, d in fill(memory, [5, 3, 7])}
    assert len(memory) == 15
    b = all_transitions(memory)
    ep, t, final = decode(b["obs"])
    nep, nt, _ = decode(b["next_obs"])
    assert np.array_equal(nep, ep) and np.array_equal(nt, t + 1)
    assert not final.any()
    for i in range(len(ep)):
        a, r, d = truth[(ep[i], t[i])]
        assert (b["action"][i], b["reward"][i], b["terminated"][i]) == (a, r, d)
    assert b["obs"].dtype == np.uint8 and b["obs"].shape == (15, *SHAPE)


def test_wraparound_keeps_exactly_the_newest_capacity_transitions():
    memory = ReplayMemory(30, SHAPE, np.random.default_rng(2))
    truth = fill(memory, [9, 11, 10, 12, 8, 10, 9, 13, 10])  # 92 transitions, 9 episodes
    assert len(memory) == 30
    b = all_transitions(memory)
    ep, t, _ = decode(b["obs"])
    assert sorted(zip(ep, t, strict=True)) == sorted((e, s) for e, s, *_ in truth[-30:])
    nep, nt, _ = decode(b["next_obs"])
    assert np.array_equal(nep, ep) and np.array_equal(nt, t + 1)


@pytest.mark.parametrize("prioritized", [False, True])
def test_short_episodes_still_hold_exactly_the_newest_capacity(prioritized):
    """Each episode keeps a slot for its last frame; where the episodes held are too short
    for the spare slots, the ring grows instead of losing transitions."""
    if prioritized:
        memory = PrioritizedReplay(20, SHAPE, np.random.default_rng(3), alpha=0.6, eps=1e-3)
    else:
        memory = ReplayMemory(20, SHAPE, np.random.default_rng(3))
    base = memory.n_slots
    truth = fill(memory, [1, 2] * 30)
    assert len(memory) == 20 and memory.n_slots > base
    ep, t, _ = decode(all_transitions(memory)["obs"])
    assert sorted(zip(ep, t, strict=True)) == sorted((e, s) for e, s, *_ in truth[-20:])
    b = memory.sample(20)
    assert np.array_equal(decode(b["next_obs"])[1], decode(b["obs"])[1] + 1)
    if prioritized:
        assert np.array_equal(memory.tree.leaves > 0, memory.valid)
        slots, _ = memory.sample_prioritized(16, 0.4)
        assert memory.valid[slots].all()
    state = memory.state_dict()  # a grown ring resumes into a fresh one
    clone = type(memory)(
        20, SHAPE, np.random.default_rng(3), **({"alpha": 0.6, "eps": 1e-3} if prioritized else {})
    )
    clone.load_state_dict(state)
    assert clone.n_slots == memory.n_slots and len(clone) == 20
    for m in (memory, clone):
        m.rng = np.random.default_rng(0)
    a, b = memory.sample(20), clone.sample(20)
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_long_episodes_never_grow_the_ring():
    memory = ReplayMemory(30, SHAPE, np.random.default_rng(3))
    base = memory.n_slots
    fill(memory, [10, 12, 9, 11] * 5)
    assert len(memory) == 30 and memory.n_slots == base


def test_final_and_pending_frames_are_never_the_obs_of_a_transition():
    memory = ReplayMemory(25, SHAPE, np.random.default_rng(4))
    fill(memory, [4, 6, 3, 5, 7, 2, 6])
    memory.add_first(frame(99, 0))
    memory.add(0, 0.0, frame(99, 1), False, False)  # the episode is still running
    for _ in range(20):
        b = memory.sample(8)
        ep, t, final = decode(b["obs"])
        assert not final.any()
        assert not ((ep == 99) & (t == 1)).any()  # pending frame has no transition yet
    ep, t, _ = decode(all_transitions(memory)["obs"])
    assert ((ep == 99) & (t == 0)).sum() == 1


def test_terminated_is_stored_truncated_is_not():
    memory = ReplayMemory(10, SHAPE, np.random.default_rng(5))
    memory.add_first(frame(0, 0))
    memory.add(1, 1.0, frame(0, 1, True), terminated=False, truncated=True)
    memory.add_first(frame(1, 0))
    memory.add(1, 1.0, frame(1, 1, True), terminated=True, truncated=False)
    b = all_transitions(memory)
    ep, _, _ = decode(b["obs"])
    assert dict(zip(ep.tolist(), b["terminated"].tolist(), strict=True)) == {0: False, 1: True}


def test_add_needs_an_open_episode():
    memory = ReplayMemory(10, SHAPE, np.random.default_rng(6))
    with pytest.raises(RuntimeError):
        memory.add(0, 0.0, frame(0, 1), False, False)
    memory.add_first(frame(0, 0))
    memory.add(0, 0.0, frame(0, 1), True, False)
    with pytest.raises(RuntimeError):  # the episode is over
        memory.add(0, 0.0, frame(0, 2), False, False)


def test_sample_needs_enough_transitions():
    memory = ReplayMemory(10, SHAPE, np.random.default_rng(7))
    fill(memory, [3])
    with pytest.raises(ValueError):
        memory.sample(4)


def test_sequences_stay_inside_one_episode_and_mask_the_padding():
    memory = ReplayMemory(60, SHAPE, np.random.default_rng(8))
    lengths = [3, 9, 1, 12, 5, 2, 14, 6, 4, 10, 7]
    truth = fill(memory, lengths)  # 73 transitions: the oldest are evicted
    stored = {(e, t) for e, t in zip(*decode(all_transitions(memory)["obs"])[:2], strict=True)}
    first_stored = {}
    for e, t in stored:
        first_stored[e] = min(t, first_stored.get(e, t))
    by_key = {(e, t): (a, r, d) for e, t, a, r, d in truth}
    L = 6
    padded_rows = 0
    for _ in range(30):
        b = memory.sample_sequences(8, L)
        assert b["frames"].shape == (8, L + 1, *SHAPE)
        assert b["mask"].shape == b["action"].shape == (8, L)
        ep, t, final = decode(b["frames"])
        for row in range(8):
            mask = b["mask"][row]
            n = int(mask.sum())
            assert mask[-1] and np.array_equal(mask, np.arange(L) >= L - n)  # left padding
            e_end, t_end = ep[row, L - 1], t[row, L - 1]
            assert n == min(L, t_end - first_stored[e_end] + 1)
            padded_rows += n < L
            # real positions and the final next frame: one episode, consecutive steps
            assert (ep[row, L - n :] == e_end).all()
            assert np.array_equal(t[row, L - n :], np.arange(t_end - n + 1, t_end + 2))
            assert not final[row, L - n : L].any()
            for j in range(L - n, L):
                a, r, d = by_key[(ep[row, j], t[row, j])]
                assert (b["action"][row, j], b["reward"][row, j]) == (a, r)
                assert b["terminated"][row, j] == d
            assert not b["terminated"][row, : L - n].any()
            assert (b["reward"][row, : L - n] == 0).all()
        assert np.shares_memory(b["obs"], b["frames"])
        assert np.array_equal(b["next_obs"], b["frames"][:, 1:])
    assert padded_rows > 0


def test_state_dict_round_trip_is_exact():
    memory = ReplayMemory(30, SHAPE, np.random.default_rng(9))
    fill(memory, [9, 11, 10, 12])
    memory.add_first(frame(50, 0))
    memory.add(2, 0.5, frame(50, 1), False, False)  # mid-episode
    state = memory.state_dict()
    fill(memory, [3])  # must not alter the saved copy
    rng_state = memory.rng.bit_generator.state
    clone = ReplayMemory(30, SHAPE, np.random.default_rng(123))
    clone.load_state_dict(state)
    memory.load_state_dict(state)
    clone.rng.bit_generator.state = rng_state
    memory.rng.bit_generator.state = rng_state
    for name in ("frames", "action", "reward", "terminated", "episode", "valid"):
        assert np.array_equal(getattr(clone, name), getattr(memory, name))
    assert len(clone) == len(memory)
    for m in (clone, memory):
        m.add(1, 1.0, frame(50, 2, True), True, False)
        fill(m, [4, 6], first_ep=51)
    a, b = clone.sample(16), memory.sample(16)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    sa, sb = clone.sample_sequences(4, 5), memory.sample_sequences(4, 5)
    assert all(np.array_equal(sa[k], sb[k]) for k in sa)
    with pytest.raises(ValueError):
        ReplayMemory(31, SHAPE, np.random.default_rng(0)).load_state_dict(state)


def test_warns_when_the_frames_will_not_fit_in_ram(monkeypatch):
    monkeypatch.setattr(replay_module, "available_memory_bytes", lambda: 10_000)
    with pytest.warns(UserWarning, match="GiB"):
        ReplayMemory(1000, (64, 64, 3), np.random.default_rng(0))
    monkeypatch.setattr(replay_module, "available_memory_bytes", lambda: None)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ReplayMemory(1000, (64, 64, 3), np.random.default_rng(0))


def test_available_memory_is_read_on_linux():
    available = replay_module.available_memory_bytes()
    assert available is None or available > 0
