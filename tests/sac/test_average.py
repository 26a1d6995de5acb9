"""The averaged policy of agent.policy_average: greedy episodes act with it, training never
reads it, and checkpoints carry it."""

import numpy as np
import pytest
import torch

from pixelreach.rl.frames import FrameStack
from pixelreach.sac.config import SACConfig

from .common import AGENTS, ENVS, make_agent, run

KINDS = sorted(AGENTS)
OBS = sorted(ENVS)


@pytest.mark.parametrize("obs_kind", OBS)
@pytest.mark.parametrize("kind", KINDS)
def test_an_average_leaves_training_exactly_as_it_was(kind, obs_kind):
    plain_env, env = ENVS[obs_kind](), ENVS[obs_kind]()
    plain = make_agent(kind, plain_env, seed=3)
    averaged = make_agent(kind, env, seed=3, policy_average=0.05)
    _, plain_out = run(plain, plain_env, 60, seed=1)
    _, averaged_out = run(averaged, env, 60, seed=1)
    assert plain_out == averaged_out and any(plain_out)  # the same losses, update by update
    nets = plain._modules()
    for name, net in averaged._modules().items():
        if name.endswith("_average"):
            continue
        for p, q in zip(net.parameters(), nets[name].parameters(), strict=True):
            assert torch.equal(p, q), name
    assert np.array_equal(plain.replay.frames, averaged.replay.frames)


@pytest.mark.parametrize("obs_kind", OBS)
@pytest.mark.parametrize("kind", KINDS)
def test_greedy_episodes_act_with_the_average(kind, obs_kind):
    env = ENVS[obs_kind]()
    agent = make_agent(kind, env, seed=0, policy_average=0.05)
    obs, _ = run(agent, env, 60, seed=2)
    average = agent.average
    kept = [p.clone() for p in average.copies["actor"].parameters()]
    for p, q in zip(average.copies["actor"].parameters(), agent.actor.parameters(), strict=True):
        assert not torch.equal(p, q)  # it lags the online actor
    agent.begin_greedy_episode()
    greedy = agent.act(obs, greedy=True)
    # The same action by hand: the averaged encoder's features, the averaged actor's output
    stack = FrameStack(agent.cfg.frame_stack).push(obs)[None] if agent.pixels else obs[None]
    with torch.no_grad():
        features = agent._obs_tensor(stack[0], average.copies.get("encoder"))
        by_hand = agent._greedy_action(average.copies["actor"], features).numpy().reshape(-1)
        online_action = agent._greedy_action(agent.actor, agent._obs_tensor(stack[0]))
    np.testing.assert_array_equal(greedy, by_hand)
    assert not np.array_equal(greedy, online_action.numpy().reshape(-1))
    assert all(
        torch.equal(p, q) for p, q in zip(kept, average.copies["actor"].parameters(), strict=True)
    )


def test_the_average_follows_by_its_weight_per_update():
    env = ENVS["pixels"]()
    agent = make_agent("sac", env, seed=0, policy_average=0.25)
    obs, _ = run(agent, env, 25, seed=0)  # learning starts at step 20
    before = [p.clone() for p in agent.average.copies.get("encoder").parameters()]
    run(agent, env, 1, obs=obs)
    for q, old, p in zip(
        agent.average.copies.get("encoder").parameters(),
        before,
        agent.pixels.encoder.parameters(),
        strict=True,
    ):
        torch.testing.assert_close(q, 0.75 * old + 0.25 * p)


@pytest.mark.parametrize("kind", KINDS)
def test_a_checkpoint_carries_the_average_and_refuses_an_agent_without_one(kind):
    env = ENVS["pixels"]()
    agent = make_agent(kind, env, seed=0, policy_average=0.1)
    run(agent, env, 40, seed=0)
    state = agent.state_dict()
    assert {"actor_average", "encoder_average"} <= set(state["nets"])
    clone = make_agent(kind, ENVS["pixels"](), seed=9, policy_average=0.1)
    clone.load_state_dict(state)
    for p, q in zip(
        clone.average.copies.get("encoder").parameters(),
        agent.average.copies.get("encoder").parameters(),
        strict=True,
    ):
        assert torch.equal(p, q)
    with pytest.raises(ValueError, match="agent.policy_average on and off"):
        make_agent(kind, ENVS["pixels"](), seed=0).load_state_dict(state)


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan")])
def test_the_average_weight_is_bounded(bad):
    with pytest.raises(ValueError, match=r"policy_average=.* must be"):
        SACConfig(policy_average=bad).validate()
