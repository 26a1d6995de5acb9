import copy

import numpy as np
import pytest
import torch

from pixelreach.dqn import DQNAgent, DQNConfig

from .fake_env import DotLineEnv
from .test_agent import make_agent, run


def lockstep(a: DQNAgent, b: DQNAgent, env_a, env_b, obs_a, obs_b, steps: int):
    """Drive two agents on two env copies; assert they act, store and learn identically."""
    for _ in range(steps):
        assert a.act(obs_a, greedy=True) == b.act(obs_b, greedy=True)
        act_a, act_b = a.act(obs_a), b.act(obs_b)
        assert act_a == act_b
        obs_a, r, term, trunc, _ = env_a.step(act_a)
        obs_b, *_ = env_b.step(act_b)
        a.observe(act_a, r, obs_a, term, trunc)
        b.observe(act_b, r, obs_b, term, trunc)
        out_a, out_b = a.learn(), b.learn()
        assert out_a is not None and out_a == out_b  # bit-identical loss and q_mean
        if term or trunc:
            obs_a, _ = env_a.reset()
            obs_b, _ = env_b.reset()
            a.begin_episode(obs_a)
            b.begin_episode(obs_b)


@pytest.mark.parametrize(
    "extra",
    [
        {},
        {"use_lstm": True, "lstm_size": 16},
        {"target_update": 7, "double_dqn": True, "optimizer": "Adam", "grad_clip": "norm"},
    ],
    ids=["dqn", "lstm", "target-double-adam"],
)
def test_save_load_continues_exactly(tmp_path, extra):
    env = DotLineEnv()
    cfg = DQNConfig(replay_size=300, batch_size=4, seq_len=4, **extra)
    agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=5)
    obs, _ = run(agent, env, 45, seed=3)
    agent.act(obs)  # mid-episode, with an advanced LSTM state
    assert agent.updates > 0
    path = tmp_path / "agent.pt"
    agent.save(path)
    env_clone = copy.deepcopy(env)
    clone = DQNAgent.load(path, env.observation_space, env.action_space)
    assert clone.cfg == agent.cfg
    assert (clone.steps, clone.updates, len(clone.replay)) == (
        agent.steps,
        agent.updates,
        len(agent.replay),
    )
    x = agent._input(np.stack([obs, env.render()]))
    agent.online.eval()
    clone.online.eval()
    with torch.no_grad():
        assert torch.equal(agent.online(x)[0], clone.online(x)[0])
    lockstep(agent, clone, env, env_clone, obs, obs.copy(), 25)
    for p, q in zip(agent.online.parameters(), clone.online.parameters(), strict=True):
        assert torch.equal(p, q)


def test_state_dict_is_a_snapshot():
    env = DotLineEnv()
    agent = make_agent(env=env, batch_size=4)
    run(agent, env, 10)
    state = agent.state_dict()
    head = state["online"]["head.weight"].clone()
    run(agent, env, 10, seed=1)
    assert not torch.equal(agent.online.head.weight, head)
    assert torch.equal(state["online"]["head.weight"], head)
    fresh = make_agent(env=env, batch_size=4, seed=99)
    fresh.load_state_dict(state)
    assert torch.equal(fresh.online.head.weight, head)
    assert fresh.steps == 10 and fresh.rng.bit_generator.state == state["rng"]


def data_only(value, where: str = "state") -> None:
    """Fail unless ``value`` is tensors, Python scalars, strings, None and containers of them."""
    if isinstance(value, dict):
        for k, v in value.items():
            assert isinstance(k, (str, int)), f"{where}: key {k!r}"
            data_only(v, f"{where}[{k!r}]")
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            data_only(v, f"{where}[{i}]")
    else:
        assert value is None or type(value) in (torch.Tensor, bool, int, float, str), (
            f"{where}: {type(value).__name__}"
        )


@pytest.mark.parametrize("extra", [{}, {"use_lstm": True}])  # the original's: test_quirks.py
def test_state_dict_is_data_only_and_loads_with_weights_only(tmp_path, extra):
    env = DotLineEnv()
    agent = make_agent(env=env, batch_size=4, seq_len=3, target_update=5, **extra)
    obs, _ = run(agent, env, 20, seed=1)
    agent.act(obs)
    data_only(agent.state_dict())
    path = tmp_path / "agent.pt"
    agent.save(path)
    state = torch.load(path, weights_only=True)
    assert state["replay"]["frames"].dtype == torch.uint8
    clone = DQNAgent.load(path, env.observation_space, env.action_space)
    assert clone.act(obs) == agent.act(obs)
    assert clone.learn() == agent.learn()


def test_replay_loads_its_older_numpy_state():
    env = DotLineEnv()
    agent = make_agent(env=env)
    run(agent, env, 12, learn=False)
    state = agent.replay.state_dict()
    old = {k: v.numpy() if torch.is_tensor(v) else v for k, v in state.items()}
    clone = make_agent(env=env)
    clone.replay.load_state_dict(old)
    for name in ("frames", "action", "reward", "terminated", "episode", "valid"):
        assert np.array_equal(getattr(clone.replay, name), getattr(agent.replay, name))
    assert len(clone.replay) == len(agent.replay)
