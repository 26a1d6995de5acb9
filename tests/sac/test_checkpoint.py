"""Checkpoints are data: weights_only loading, an identical next step, an exact resume."""

import copy
import io

import numpy as np
import pytest
import torch

from .common import AGENTS, ENVS, make_agent, run
from .point_env import PointGoalEnv

KINDS = sorted(AGENTS)
OBS = sorted(ENVS)  # each test on the state and on frames (the encoders join the checkpoint)


def assert_plain_data(value, where="state"):
    """Only tensors, Python scalars/str/None and plain lists/tuples/dicts of them."""
    if value is None or isinstance(value, torch.Tensor):
        return
    if type(value) in (int, float, bool, str):
        return
    if type(value) in (list, tuple):
        for i, item in enumerate(value):
            assert_plain_data(item, f"{where}[{i}]")
        return
    assert type(value) is dict, f"{where} is a {type(value).__name__}"
    for key, item in value.items():
        assert type(key) in (str, int), f"{where} has a {type(key).__name__} key"
        assert_plain_data(item, f"{where}[{key!r}]")


def through_bytes(state: dict) -> dict:
    buffer = io.BytesIO()
    torch.save(state, buffer)
    buffer.seek(0)
    return torch.load(buffer, weights_only=True)


def parameters(agent) -> dict[str, torch.Tensor]:
    return {
        f"{net}.{name}": p
        for net, module in agent._modules().items()
        for name, p in module.state_dict().items()
    } | {n: getattr(agent, n) for n in agent._TENSORS}


def assert_same_parameters(a, b):
    pa, pb = parameters(a), parameters(b)
    assert pa.keys() == pb.keys()
    for name in pa:
        assert torch.equal(pa[name], pb[name]), name


@pytest.mark.parametrize("obs_kind", OBS)
@pytest.mark.parametrize("kind", KINDS)
def test_state_dict_is_plain_data(kind, obs_kind):
    env = ENVS[obs_kind]()
    agent = make_agent(kind, env)
    obs, _ = run(agent, env, 40)  # mid-episode, after some updates
    agent.act(obs)
    state = agent.state_dict()
    assert_plain_data(state)
    assert state["replay"]["rows"] == 40 and len(state["replay"]["order"]) == 40
    assert (state["stack"] is not None) == (obs_kind == "pixels")  # the frames acted on
    assert state["algorithm"] == kind and state["cfg"]["hidden_sizes"] == (32, 32)
    assert ("encoder" in state["nets"]) == (obs_kind == "pixels")


@pytest.mark.parametrize("obs_kind", OBS)
@pytest.mark.parametrize("kind", KINDS)
def test_weights_only_reload_gives_the_same_next_action_and_loss(kind, obs_kind):
    env = ENVS[obs_kind]()
    agent = make_agent(kind, env, seed=7)
    obs, _ = run(agent, env, 45)
    assert agent.updates > 0
    clone = make_agent(kind, env, seed=99)  # the checkpoint's seed and state win
    clone.load_state_dict(through_bytes(agent.state_dict()))
    assert (clone.steps, clone.updates, len(clone.replay), clone.seed) == (
        agent.steps,
        agent.updates,
        len(agent.replay),
        7,
    )
    assert clone.exploration == agent.exploration
    assert_same_parameters(agent, clone)
    assert np.array_equal(agent.act(obs, greedy=True), clone.act(obs, greedy=True))
    action, cloned_action = agent.act(obs), clone.act(obs)
    assert np.array_equal(action, cloned_action)
    env_clone = copy.deepcopy(env)
    nxt, reward, term, trunc, _ = env.step(action)
    env_clone.step(cloned_action)
    for a in (agent, clone):
        a.observe(action, reward, nxt, term, trunc)
    out, cloned_out = agent.learn(), clone.learn()
    assert out is not None and out == cloned_out  # bit-identical losses and q_mean


@pytest.mark.parametrize("n_step", [1, 3])  # 3: the checkpoint holds a partial window
@pytest.mark.parametrize("obs_kind", OBS)
@pytest.mark.parametrize("kind", KINDS)
def test_resume_equals_an_unbroken_run(kind, obs_kind, n_step, tmp_path):
    n, m = 50, 41  # an odd split: TD3's delayed updates straddle it
    unbroken_env, env = ENVS[obs_kind](), ENVS[obs_kind]()
    unbroken = make_agent(kind, unbroken_env, seed=2, n_step=n_step)
    _, unbroken_out = run(unbroken, unbroken_env, n + m, seed=5)

    first = make_agent(kind, env, seed=2, n_step=n_step)
    obs, first_out = run(first, env, n, seed=5)
    path = tmp_path / "agent.pt"
    first.save(path)
    assert n_step == 1 or first.replay._waiting  # mid-episode: steps whose rows wait
    del first
    resumed = AGENTS[kind][0].load(path, env.observation_space, env.action_space)
    _, resumed_out = run(resumed, env, m, obs=obs)

    assert first_out + resumed_out == unbroken_out
    assert_same_parameters(resumed, unbroken)
    assert (resumed.steps, resumed.updates) == (unbroken.steps, unbroken.updates)
    assert np.array_equal(resumed.replay.reward, unbroken.replay.reward)
    for opt in resumed._OPTIMIZERS:
        a = getattr(resumed, opt).state_dict()["state"]
        b = getattr(unbroken, opt).state_dict()["state"]
        assert all(torch.equal(a[i][k], b[i][k]) for i in a for k in a[i])


def test_state_dict_is_a_snapshot():
    env = PointGoalEnv()
    agent = make_agent("sac", env)
    obs, _ = run(agent, env, 30)
    state = agent.state_dict()
    frozen = {k: v.clone() for k, v in state["nets"]["actor"].items()}
    alpha = state["tensors"]["log_alpha"].clone()
    run(agent, env, 10, obs=obs)
    assert all(torch.equal(state["nets"]["actor"][k], v) for k, v in frozen.items())
    assert torch.equal(state["tensors"]["log_alpha"], alpha)
    assert not torch.equal(agent.log_alpha.detach(), alpha)


def test_a_checkpoint_loads_only_into_its_own_algorithm():
    env = PointGoalEnv()
    state = make_agent("sac", env).state_dict()
    with pytest.raises(ValueError, match="'sac' checkpoint cannot load into TD3Agent"):
        make_agent("td3", env).load_state_dict(state)


def test_a_checkpoint_of_the_old_stack_replay_is_refused_in_one_line():
    """Before issue 38 SAC and TD3 stored each row's obs and next_obs stacks; such a replay
    cannot become the slot replay (its episodes' frames are not recoverable in order)."""
    env = PointGoalEnv()
    agent = make_agent("sac", env)
    run(agent, env, 5, learn=False)
    state = agent.state_dict()
    rows = torch.zeros(5, 6)
    state["replay"] = {"obs": rows, "next_obs": rows, "capacity": 500, "cursor": 5, "size": 5}
    state.pop("stack")
    with pytest.raises(ValueError, match="start the run afresh") as err:
        make_agent("sac", env).load_state_dict(state)
    assert "\n" not in str(err.value)
