"""SAC and TD3 from frames: the stack acted on and stored, DrQ's shift, and what trains the
encoder (the critic's loss only; the actor reads its features detached)."""

import numpy as np
import pytest
import torch

from pixelreach.rl.replay_size import slots_for
from pixelreach.rl.stacks import row_batch
from pixelreach.sac.config import SACConfig

from .common import AGENTS, make_agent, run
from .point_env import PixelPointEnv, PointGoalEnv

KINDS = sorted(AGENTS)


def test_a_stack_repeats_the_first_frame_then_drops_the_oldest():
    env = PixelPointEnv()
    agent = make_agent("sac", env, frame_stack=3)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    first = agent.pixels.stack.current
    assert first.shape == (32, 32, 9)
    assert all(np.array_equal(first[..., 3 * i : 3 * i + 3], obs) for i in range(3))
    action = agent.act(obs)
    nxt, reward, terminated, truncated, _ = env.step(action)
    agent.observe(action, reward, nxt, terminated, truncated)
    row = row_batch(agent.replay, 0, 3, 1, agent.cfg.gamma, slots=agent.replay.row_slots())
    stored = row["next_obs"][0]
    assert np.array_equal(row["obs"][0], first)
    assert np.array_equal(stored[..., :6], np.concatenate([obs, obs], -1))
    assert np.array_equal(stored[..., 6:], nxt)
    assert np.array_equal(agent.pixels.stack.current, stored)  # what the next act() reads
    assert agent.replay.frames.dtype == np.uint8 and agent.replay.frames.shape[1:] == obs.shape


def test_a_training_act_must_see_the_frame_last_stored():
    env = PixelPointEnv()
    agent = make_agent("td3", env)
    obs, _ = env.reset(seed=0)
    with pytest.raises(RuntimeError, match="begin_episode"):
        agent.act(obs)  # no episode begun
    agent.begin_episode(obs)
    other, _ = env.reset(seed=1)
    with pytest.raises(RuntimeError, match="stored last"):
        agent.act(other)
    agent.act(other, greedy=True)  # a greedy episode keeps its own stack: no error


def test_a_greedy_episode_stacks_its_own_frames_and_begin_greedy_episode_restarts_them():
    env = PixelPointEnv()
    agent = make_agent("sac", env, frame_stack=2)
    first, _ = env.reset(seed=0)
    second, *_ = env.step(np.ones(2, np.float32))
    agent.begin_greedy_episode()
    a = agent.act(first, greedy=True)
    b = agent.act(second, greedy=True)  # the stack now holds first and second
    agent.begin_greedy_episode()
    assert np.array_equal(agent.act(first, greedy=True), a)
    agent.begin_greedy_episode()
    fresh = agent.act(second, greedy=True)  # second alone, twice
    assert not np.array_equal(fresh, b)


def test_the_shift_moves_each_replayed_stack_reproducibly_under_the_agents_rng():
    env = PixelPointEnv()
    agent = make_agent("sac", env, augment_shift=3)
    run(agent, env, 30, learn=False)
    batch = row_batch(agent.replay, 8, agent.cfg.frame_stack, 1, agent.cfg.gamma)

    def features(seed: int, shift: int) -> torch.Tensor:
        agent.pixels.cfg.augment_shift = shift
        rng = np.random.default_rng(seed)
        with torch.no_grad():
            return agent.pixels.features(batch["obs"], batch["next_obs"], rng)[0]

    assert torch.equal(features(5, 3), features(5, 3))
    assert not torch.equal(features(5, 3), features(6, 3))
    with torch.no_grad():
        unshifted = agent.pixels.encode(batch["obs"])
    assert torch.equal(features(5, 0), unshifted)
    assert features(5, 3).shape == (8, 8) and features(5, 3).abs().max() < 1  # tanh features


@pytest.mark.parametrize("kind", KINDS)
def test_only_the_critics_loss_reaches_the_encoder(kind):
    """Each encoder parameter gets exactly one gradient per update (the critic's backward);
    the actor's (and alpha's) losses, run after it in the same update, add none."""
    env = PixelPointEnv()
    agent = make_agent(kind, env, learning_starts=16, batch_size=8)
    run(agent, env, 20, learn=False)
    calls = []
    for name, p in agent.pixels.encoder.named_parameters():
        p.register_hook(lambda grad, name=name: calls.append(name))
    actor_before = [p.clone() for p in agent.actor.parameters()]
    for _ in range(agent.cfg.policy_delay if kind == "td3" else 1):
        agent.learn()  # TD3's actor steps on every policy_delay-th update
    n = len(list(agent.pixels.encoder.parameters()))
    updates = agent.cfg.policy_delay if kind == "td3" else 1
    assert len(calls) == n * updates  # the critic's, once an update
    assert any(
        not torch.equal(a, b) for a, b in zip(actor_before, agent.actor.parameters(), strict=True)
    )
    encoder = {id(p) for p in agent.pixels.encoder.parameters()}
    held = {id(p) for g in agent.critic_optimizer.param_groups for p in g["params"]}
    assert encoder <= held
    for name in agent._OPTIMIZERS:
        if name != "critic_optimizer":
            params = {id(p) for g in getattr(agent, name).param_groups for p in g["params"]}
            assert not params & encoder, name
    assert all(not p.requires_grad for p in agent.pixels.encoder_target.parameters())


@pytest.mark.parametrize("kind", KINDS)
def test_the_target_encoder_follows_the_online_one_by_its_own_tau(kind):
    env = PixelPointEnv()
    agent = make_agent(kind, env, learning_starts=16, batch_size=8, encoder_tau=0.5)
    run(agent, env, 20, learn=False)
    online, target = agent.pixels.encoder, agent.pixels.encoder_target
    assert all(
        torch.equal(a, b) for a, b in zip(online.parameters(), target.parameters(), strict=True)
    )
    for _ in range(2):  # TD3 moves its targets on every second update
        agent.learn()
    for p, q in zip(online.parameters(), target.parameters(), strict=True):
        assert not torch.equal(p, q)  # halfway, not a copy
    w_before = [p.clone() for p in target.parameters()]
    theta = [p.clone() for p in online.parameters()]
    agent.pixels.update_target()
    for q, old, p in zip(target.parameters(), w_before, theta, strict=True):
        torch.testing.assert_close(q, 0.5 * old + 0.5 * p)


def test_a_pixel_checkpoint_does_not_load_into_a_state_agent():
    state = make_agent("sac", PixelPointEnv()).state_dict()
    with pytest.raises(ValueError, match="pixels and state differ"):
        make_agent("sac", PointGoalEnv()).load_state_dict(state)


def test_the_pixel_fields_are_bounded():
    with pytest.raises(ValueError, match=r"frame_stack=0 must be a whole number in \[1, 16\]"):
        SACConfig(frame_stack=0).validate()
    with pytest.raises(ValueError, match=r"augment_shift=-1 must be a whole number in \[0, 16\]"):
        SACConfig(augment_shift=-1).validate()
    with pytest.raises(ValueError, match=r"encoder_tau=0.0 must be in \(0, 1\]"):
        SACConfig(encoder_tau=0.0).validate()


def test_the_footprint_counts_uint8_stacks_and_the_encoders_work():
    from pixelreach.cli.checks import config_of
    from pixelreach.sac.footprint import footprint

    cfg = config_of(["+experiment=reach_sac_pixels"])
    fp = footprint(cfg.agent, cfg.env)
    replay = next(p for p in fp.memory if p.what == "replay")
    # each 64 x 64 x 3 uint8 frame once (in slots_for(40,000) slots); no stacks, no s' copies
    slots = slots_for(40_000) + 3 - 1  # and the steps that wait for their 3-step rows
    assert replay.amount == slots * (64 * 64 * 3 + 2 * 4 + 8 + 8 + 2) + 40_000 * 8
    assert replay.amount < 0.6e9 < 40_000 * 2 * 64 * 64 * 9  # the old stack replay's
    state = config_of(
        [
            "+experiment=reach_sac_pixels",
            "env.obs=state",
            "agent.frame_stack=1",
            "agent.augment_shift=0",
        ]
    )
    (pixel_flops,), (state_flops,) = fp.flops, footprint(state.agent, state.env).flops
    assert pixel_flops.amount > 20 * state_flops.amount  # the convolutions dominate
