"""The optional agent components, each against its own mathematics, then all together."""

import copy

import gymnasium as gym
import numpy as np
import pytest
import torch

from pixelreach.dqn import DQNAgent, DQNConfig, QNetwork, ReplayMemory
from pixelreach.dqn.network import dueling_q
from pixelreach.dqn.per import PrioritizedReplay, SumTree
from pixelreach.dqn.sampling import build_batch
from pixelreach.rl.frames import random_shift, stack_frames
from pixelreach.rl.stacks import discount_powers, stack_slots
from pixelreach.rl.stacks import n_step_returns as walk

from . import test_checkpoint
from .fake_env import DotLineEnv
from .test_agent import run
from .test_learning import Greedy, success_rate

SHAPE = (2, 2, 1)


def frame(g: int) -> np.ndarray:
    """A frame that names itself: every pixel is its number g."""
    return np.full(SHAPE, g, dtype=np.uint8)


def fill(replay: ReplayMemory, episodes) -> int:
    """Episodes as (rewards, end) with end in {"terminated", "truncated", "open"}; frames are
    numbered in write order. Returns the number of frames written."""
    g = 0
    for rewards, end in episodes:
        replay.add_first(frame(g))
        g += 1
        for i, r in enumerate(rewards):
            last = i == len(rewards) - 1
            term, trunc = last and end == "terminated", last and end == "truncated"
            replay.add(0, r, frame(g), term, trunc)
            g += 1
    return g


def slot_of(replay: ReplayMemory, g: int) -> int:
    return g % replay.n_slots


# ----------------------------------------------------------------------- n-step


def n_step_returns(replay, slots, n, gamma):
    """The DQN's n-step walk (rl/stacks.py) with its powers of γ, discount 0 when terminated
    (as build_batch gives it)."""
    ret, discount, boot, term = walk(replay, slots, n, discount_powers(gamma, n, by_pow=False))
    return ret, np.where(term, np.float32(0), discount), boot, term


def test_n_step_target_by_hand_with_termination_truncation_and_an_open_episode():
    replay = ReplayMemory(100, SHAPE, np.random.default_rng(0))
    # frames 0-5 (terminates), 6-8 (truncated), 9-10 (still open)
    fill(replay, [([1, 2, 3, 4, 5], "terminated"), ([10, 20], "truncated"), ([7], "open")])
    gamma = 0.5
    slots = np.array([0, 2, 3, 4, 6, 7, 9])
    ret, discount, boot, term = n_step_returns(replay, slots, 3, gamma)
    expected = [  # (return, discount, bootstrap frame, terminated)
        (1 + 0.5 * 2 + 0.25 * 3, 0.125, 3, False),  # full three steps
        (3 + 0.5 * 4 + 0.25 * 5, 0.0, 5, True),  # terminates at the third step
        (4 + 0.5 * 5, 0.0, 5, True),  # terminates at the second step
        (5, 0.0, 5, True),
        (10 + 0.5 * 20, 0.25, 8, False),  # truncated after two: bootstrap with γ²
        (20, 0.5, 8, False),
        (7, 0.5, 10, False),  # open episode: bootstrap from the pending frame
    ]
    np.testing.assert_allclose(ret, [e[0] for e in expected])
    np.testing.assert_allclose(discount, [e[1] for e in expected])
    assert boot.tolist() == [e[2] for e in expected]
    assert term.tolist() == [e[3] for e in expected]
    one = n_step_returns(replay, slots, 1, gamma)  # n = 1 is the one-step transition
    np.testing.assert_allclose(one[0], replay.reward[slots])
    np.testing.assert_allclose(one[1], np.where(replay.terminated[slots], 0, gamma))


def test_agent_target_is_the_n_step_return_plus_discounted_bootstrap():
    space = gym.spaces.Box(0, 255, (32, 32, 3), np.uint8)
    cfg = DQNConfig(replay_size=50, batch_size=3, n_step=3, gamma=0.5)
    agent = DQNAgent(space, gym.spaces.Discrete(2), cfg, seed=0)
    rng = np.random.default_rng(1)
    frames = rng.integers(0, 256, (5, 32, 32, 3), dtype=np.uint8)
    agent.begin_episode(frames[0])
    for t, r in enumerate([1.0, 2.0, 3.0, 4.0]):
        agent.observe(1, r, frames[t + 1], t == 3, False)
    batch = build_batch(agent.replay, np.array([0, 1, 2]), 1, 3, 0.5)
    agent.online.eval()
    with torch.no_grad():
        _, _, target = agent.td_loss(batch)
        v3 = agent.online(agent._input(frames[3:4]))[0].max()
    torch.testing.assert_close(target[0], 1 + 0.5 * 2 + 0.25 * 3 + 0.125 * v3)
    torch.testing.assert_close(target[1], torch.tensor(2 + 0.5 * 3 + 0.25 * 4))  # terminated
    torch.testing.assert_close(target[2], torch.tensor(3 + 0.5 * 4))


# ------------------------------------------------------------------------ shift


def coordinate_images(b: int, h: int, w: int) -> np.ndarray:
    rows, cols = np.meshgrid(np.arange(h), np.arange(w), indexing="ij")
    image = np.stack([rows, cols], axis=-1).astype(np.uint8)
    return np.repeat(image[None], b, axis=0)


def test_shift_moves_every_pixel_by_one_offset_within_range_clamped_at_edges():
    h, w, shift = 12, 10, 3
    images = coordinate_images(500, h, w)
    out = random_shift(images, shift, np.random.default_rng(0))
    assert out.shape == images.shape and out.dtype == np.uint8
    rows, cols = np.arange(h), np.arange(w)
    offsets = set()
    for b in range(len(out)):
        dy = int(out[b, h // 2, 0, 0]) - h // 2  # read off an interior pixel
        dx = int(out[b, 0, w // 2, 1]) - w // 2
        assert abs(dy) <= shift and abs(dx) <= shift
        want_rows = np.clip(rows + dy, 0, h - 1)[:, None]
        want_cols = np.clip(cols + dx, 0, w - 1)[None, :]
        assert np.array_equal(out[b, ..., 0], np.broadcast_to(want_rows, (h, w)))
        assert np.array_equal(out[b, ..., 1], np.broadcast_to(want_cols, (h, w)))
        offsets.add((dy, dx))
    assert len(offsets) == (2 * shift + 1) ** 2  # drawn per sample, rows and columns apart


def test_shift_zero_is_the_identity_and_the_generator_seeds_it():
    images = coordinate_images(4, 8, 8)
    assert random_shift(images, 0, np.random.default_rng(0)) is images
    a = random_shift(images, 2, np.random.default_rng(7))
    b = random_shift(images, 2, np.random.default_rng(7))
    assert np.array_equal(a, b)


# ---------------------------------------------------------------------- dueling


def test_dueling_mean_over_actions_is_v_and_a_constant_in_a_changes_nothing():
    torch.manual_seed(0)
    value, adv = torch.randn(5, 1), torch.randn(5, 4)
    q = dueling_q(value, adv)
    torch.testing.assert_close(q.mean(dim=-1, keepdim=True), value)
    torch.testing.assert_close(dueling_q(value, adv + 3.5), q)
    assert torch.equal(q.argmax(-1), adv.argmax(-1))


def test_dueling_network_q_averages_to_its_value_stream():
    torch.manual_seed(0)
    net = QNetwork((3, 32, 32), 3, dueling=True).eval()
    x = torch.rand(4, 3, 32, 32)
    with torch.no_grad():
        q, _ = net(x)
        v = net.value(net.trunk(x))
    torch.testing.assert_close(q.mean(-1, keepdim=True), v)
    assert QNetwork((3, 32, 32), 3).value is None


# ------------------------------------------------------------------- frame stack


def test_stacks_repeat_the_first_frame_and_never_cross_episodes():
    replay = ReplayMemory(100, SHAPE, np.random.default_rng(0))
    fill(replay, [([0, 0], "terminated"), ([0, 0, 0, 0], "truncated")])  # frames 0-2, 3-7
    stacks = replay.frames[stack_slots(replay, np.arange(8), 3)][..., 0, 0, 0]
    assert stacks.tolist() == [
        [0, 0, 0],
        [0, 0, 1],
        [0, 1, 2],
        [3, 3, 3],  # a new episode: frame 2 is not in it
        [3, 3, 4],
        [3, 4, 5],
        [4, 5, 6],
        [5, 6, 7],
    ]
    batch = build_batch(replay, np.array([1, 4]), 3, 1, 0.9)
    assert batch["obs"].shape == (2, 2, 2, 3)  # k·C channels
    assert batch["obs"][:, 0, 0].tolist() == [[0, 0, 1], [3, 3, 4]]
    assert batch["next_obs"][:, 0, 0].tolist() == [[0, 1, 2], [3, 4, 5]]


def test_stacks_in_a_wrapped_memory_use_only_frames_still_held():
    replay = ReplayMemory(6, SHAPE, np.random.default_rng(0), extra_slots=2)  # 8 slots
    written = fill(replay, [([0] * 10, "open")])  # frames 0-10, one episode
    oldest = written - replay.n_slots  # frame 3 is the oldest still held
    slots = [slot_of(replay, g) for g in (oldest, oldest + 1, oldest + 3)]
    stacks = replay.frames[stack_slots(replay, np.array(slots), 3)][..., 0, 0, 0]
    assert stacks.tolist() == [[3, 3, 3], [3, 3, 4], [4, 5, 6]]


def test_stack_frames_groups_channels_oldest_first_for_any_channel_count():
    frames = np.arange(3 * 2 * 2 * 6, dtype=np.uint8).reshape(3, 2, 2, 6)  # k=3, C=6
    stacked = stack_frames(frames)
    assert stacked.shape == (2, 2, 18)
    for i in range(3):
        assert np.array_equal(stacked[..., 6 * i : 6 * (i + 1)], frames[i])


def test_acting_stacks_are_the_replays_stacks():
    env = DotLineEnv()
    cfg = DQNConfig(replay_size=200, batch_size=4, frame_stack=3)
    agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=0)
    assert agent.online.in_shape == (9, 32, 32)
    seen = []
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    for _ in range(40):  # several episodes
        action = agent.act(obs)
        seen.append(stack_frames(agent._stack.frames))
        obs, r, term, trunc, _ = env.step(action)
        agent.observe(action, r, obs, term, trunc)
        if term or trunc:
            obs, _ = env.reset()
            agent.begin_episode(obs)
    slots = np.flatnonzero(agent.replay.valid)  # in write order: no wrap yet
    assert len(slots) == len(seen)
    batch = build_batch(agent.replay, slots, 3, 1, 0.9)
    assert np.array_equal(batch["obs"], np.stack(seen))
    agent.begin_greedy_episode()
    assert agent._stack.frames is None


def test_six_channel_frames_stack_and_learn():
    space = gym.spaces.Box(0, 255, (32, 32, 6), np.uint8)
    cfg = DQNConfig(replay_size=50, batch_size=4, frame_stack=2, n_step=2)
    agent = DQNAgent(space, gym.spaces.Discrete(3), cfg, seed=0)
    assert agent.online.in_shape == (12, 32, 32)
    rng = np.random.default_rng(0)
    agent.begin_episode(space.sample())
    for t in range(6):
        agent.act(rng.integers(0, 256, (32, 32, 6), dtype=np.uint8))
        agent.observe(0, 1.0, space.sample(), False, t == 5)
    assert agent.learn() is not None


# -------------------------------------------------------------------------- PER


def test_sum_tree_finds_the_cumulative_interval():
    tree = SumTree(5)
    values = np.array([1.0, 0.0, 2.0, 0.5, 3.0])
    tree.set(np.arange(5), values)
    assert tree.total == pytest.approx(6.5)
    mass = np.linspace(0, 6.5, 200, endpoint=False)
    expected = np.searchsorted(np.cumsum(values), mass, side="right")
    assert np.array_equal(tree.find(mass), expected)
    tree.set(np.array([2, 2]), np.array([9.0, 0.25]))  # the last assignment wins
    assert tree.get(np.array([2]))[0] == 0.25 and tree.total == pytest.approx(4.75)


@pytest.mark.parametrize("alpha", [1.0, 0.5])
def test_per_samples_in_proportion_to_priority_to_the_alpha(alpha):
    replay = PrioritizedReplay(20, SHAPE, np.random.default_rng(0), alpha=alpha, eps=0.0)
    fill(replay, [([0, 0], "terminated"), ([0, 0], "truncated")])  # slots 0, 1, 3, 4
    slots = np.flatnonzero(replay.valid)
    assert slots.tolist() == [0, 1, 3, 4]
    priority = np.array([1.0, 2.0, 3.0, 4.0])
    replay.update_priorities(slots, priority)
    counts = np.zeros(replay.n_slots)
    for _ in range(5000):
        drawn, _ = replay.sample_prioritized(4, beta=0.5)
        np.add.at(counts, drawn, 1)
    assert counts[~replay.valid].sum() == 0  # episode ends and the pending slot: never
    want = priority**alpha / (priority**alpha).sum()
    np.testing.assert_allclose(counts[slots] / counts.sum(), want, atol=0.01)


def test_per_weights_are_normalised_to_one_and_follow_beta():
    replay = PrioritizedReplay(20, SHAPE, np.random.default_rng(0), alpha=1.0, eps=0.0)
    fill(replay, [([0, 0, 0, 0], "open")])
    slots = np.flatnonzero(replay.valid)
    replay.update_priorities(slots, np.array([1.0, 2.0, 4.0, 8.0]))
    for _ in range(20):
        drawn, weight = replay.sample_prioritized(4, beta=0.5)
        assert weight.max() == pytest.approx(1.0)
        prob = replay.tree.get(drawn) / replay.tree.total
        np.testing.assert_allclose(weight, (prob.min() / prob) ** 0.5, rtol=1e-6)


def test_per_priorities_follow_validity_through_eviction_and_new_entries_get_the_max():
    replay = PrioritizedReplay(10, SHAPE, np.random.default_rng(0), alpha=0.7, extra_slots=3)
    for _ in range(6):
        fill(replay, [([0.0] * 4, "terminated")])
        assert np.array_equal(replay.tree.leaves > 0, replay.valid)
        slots, _ = replay.sample_prioritized(4, beta=0.4)
        replay.update_priorities(slots, np.full(4, 5.0))
    assert replay.max_priority == pytest.approx(5.0 + replay.eps)
    replay.add_first(frame(0))
    replay.add(0, 0.0, frame(1), False, False)
    new = np.flatnonzero(replay.valid)[-1]
    assert replay.tree.get(np.array([new]))[0] == pytest.approx((5.0 + replay.eps) ** 0.7)
    clone = PrioritizedReplay(10, SHAPE, np.random.default_rng(0), alpha=0.7, extra_slots=3)
    clone.load_state_dict(replay.state_dict())
    assert np.array_equal(clone.tree.nodes, replay.tree.nodes)
    uniform = ReplayMemory(10, SHAPE, np.random.default_rng(0), extra_slots=3)
    fill(uniform, [([0.0] * 4, "open")])
    clone.load_state_dict(uniform.state_dict())
    assert np.array_equal(clone.tree.leaves, uniform.valid.astype(float))


# -------------------------------------------------------------------- the agent

ALL_ON = {
    "frame_stack": 2,
    "n_step": 3,
    "dueling": True,
    "augment_shift": 2,
    "prioritized": True,
}


@pytest.mark.parametrize(
    "field, value",
    [("frame_stack", 0), ("n_step", 0), ("augment_shift", -1), ("per_alpha", 1.5)]
    + [("per_beta", -0.1), ("per_beta_steps", 0), ("per_eps", 0.0)],
)
def test_validate_rejects_bad_component_values(field, value):
    with pytest.raises(ValueError, match=field):
        DQNConfig(**{field: value}).validate()


@pytest.mark.parametrize("field", ["frame_stack", "n_step", "augment_shift", "prioritized"])
def test_components_that_need_single_transitions_refuse_lstm(field):
    with pytest.raises(ValueError, match=f"{field}=.* is not supported with use_lstm"):
        DQNConfig(use_lstm=True, **{field: ALL_ON[field]}).validate()
    DQNConfig(use_lstm=True, dueling=True).validate()


def test_defaults_switch_every_component_off():
    cfg = DQNConfig()
    assert (cfg.frame_stack, cfg.n_step, cfg.dueling) == (1, 1, False)
    assert (cfg.augment_shift, cfg.prioritized) == (0, False)


def test_per_beta_anneals_to_one():
    env = DotLineEnv()
    cfg = DQNConfig(replay_size=100, prioritized=True, per_beta=0.4, per_beta_steps=10)
    agent = DQNAgent(env.observation_space, env.action_space, cfg)
    assert agent.per_beta == pytest.approx(0.4)
    run(agent, env, 5, learn=False)
    assert agent.per_beta == pytest.approx(0.7)
    run(agent, env, 10, learn=False)
    assert agent.per_beta == 1.0


def test_lstm_with_a_dueling_head_learns():
    env = DotLineEnv()
    cfg = DQNConfig(replay_size=100, batch_size=2, seq_len=3, use_lstm=True, dueling=True)
    agent = DQNAgent(env.observation_space, env.action_space, cfg)
    _, results = run(agent, env, 12)
    assert results[-1] is not None and np.isfinite(results[-1]["loss"])


def test_save_load_continues_exactly_with_every_component_on(tmp_path):
    env = DotLineEnv()
    cfg = DQNConfig(replay_size=300, batch_size=4, target_update=5, **ALL_ON)
    agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=5)
    obs, _ = run(agent, env, 45, seed=3)
    agent.act(obs)  # mid-episode, with a part-filled acting stack
    assert agent.updates > 0
    agent.save(tmp_path / "agent.pt")
    env_clone = copy.deepcopy(env)
    clone = DQNAgent.load(tmp_path / "agent.pt", env.observation_space, env.action_space)
    assert clone.cfg == agent.cfg
    assert np.array_equal(clone._stack.frames, agent._stack.frames)
    assert np.array_equal(clone.replay.tree.nodes, agent.replay.tree.nodes)
    test_checkpoint.lockstep(agent, clone, env, env_clone, obs, obs.copy(), 25)
    for p, q in zip(agent.online.parameters(), clone.online.parameters(), strict=True):
        assert torch.equal(p, q)


@pytest.mark.slow
def test_learns_the_fake_env_with_every_component_on():
    env = DotLineEnv()
    cfg = DQNConfig(replay_size=3000, **ALL_ON)
    agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=0)
    run(agent, env, 1800, seed=1)
    assert success_rate(env, Greedy(agent)) >= 0.9
