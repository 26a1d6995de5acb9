"""The original agent's quirks as AgentConfig switches, each off by default."""

import hashlib

import pytest

from .fake_env import DotLineEnv
from .test_agent import make_agent, run

# Digests of trajectory_digest() computed with the code as it was before the quirk switches
# existed: the default agent must stay bit-for-bit what it was. Losses are rounded to 5
# significant digits so that a CPU with other SIMD kernels still matches.
GOLDEN = {
    "dqn": ({}, "68b2169cdd535166"),
    "lstm": ({"use_lstm": True, "lstm_size": 8}, "154dd4aa4ee137a2"),
    "target-double-adam": (
        {"target_update": 5, "double_dqn": True, "optimizer": "Adam"},
        "f7621b797c1402a2",
    ),
}


def trajectory(**cfg) -> str:
    """Actions, losses, mean Q and the final parameter sum of 14 seeded training steps."""
    env = DotLineEnv()
    agent = make_agent(seed=3, env=env, batch_size=4, seq_len=3, **cfg)
    actions = []
    act = agent.act
    agent.act = lambda obs, greedy=False: actions.append(act(obs, greedy)) or actions[-1]
    _, results = run(agent, env, 14, seed=2)
    losses = [f"{r['loss']:.5g},{r['q_mean']:.5g}" for r in results if r is not None]
    total = sum(p.double().sum().item() for p in agent.online.parameters())
    return f"{actions}|{losses}|{total:.5g}"


@pytest.mark.parametrize("name", list(GOLDEN))
def test_default_agent_trajectory_is_unchanged(name):
    cfg, digest = GOLDEN[name]
    assert hashlib.sha256(trajectory(**cfg).encode()).hexdigest()[:16] == digest
