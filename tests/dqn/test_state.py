"""The DQN on a state observation (the state oracle): an MLP in place of the conv trunk, float32
vectors in the replay, and the rest of the agent as on pixels."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

from pixelreach.agent import UpdatesStopped
from pixelreach.dqn import DQNAgent, DQNConfig
from pixelreach.dqn.state_network import StateQNetwork

from .fake_env import DotLineStateEnv
from .test_agent import run
from .test_learning import Fixed, Greedy, success_rate


def make(seed: int = 0, **cfg) -> tuple[DQNAgent, DotLineStateEnv]:
    env = DotLineStateEnv()
    cfg.setdefault("replay_size", 3000)
    return DQNAgent(env.observation_space, env.action_space, DQNConfig(**cfg), seed=seed), env


def test_the_state_env_passes_the_gymnasium_checker():
    check_env(DotLineStateEnv(), skip_render_check=True)


def test_an_mlp_reads_the_state_and_the_replay_keeps_its_floats():
    agent, env = make(hidden_sizes=(32, 16), dueling=True)
    assert isinstance(agent.online, StateQNetwork)
    widths = [m.out_features for m in agent.online.trunk if isinstance(m, torch.nn.Linear)]
    assert widths == [32, 16]
    run(agent, env, 40)
    assert agent.replay.frames.dtype == np.float32
    kept = agent.replay.frames[: len(agent.replay)]
    assert set(np.unique(kept * env.n_cells).round(6)) <= set(range(env.n_cells))
    assert np.any((kept > 0) & (kept < 1))  # fractions, not truncated to integers


@pytest.mark.slow
def test_the_state_dqn_learns_the_task_far_beyond_random():
    """The median greedy success of 5 seeds is at least 0.85; no fixed policy passes 0.6 (as
    the pixel agent's test). Measured on an AMD EPYC (AVX2), seeds 0-4: 1.0 each."""
    rng = np.random.default_rng(0)
    env = DotLineStateEnv()
    random = success_rate(env, Fixed(lambda: int(rng.integers(2))), episodes=200)
    assert random <= 0.6
    learned = []
    for seed in range(5):
        agent, env = make(seed, optimizer="Adam", lr=1e-3, batch_size=32, target_update=100)
        run(agent, env, 1500, seed=seed + 1)
        learned.append(success_rate(env, Greedy(agent)))
    assert np.median(learned) >= 0.85, learned


def test_a_checkpoint_round_trip_acts_and_learns_the_same(tmp_path):
    agent, env = make(policy_average=0.1, learning_starts=10, batch_size=8)
    obs, _ = run(agent, env, 60)
    agent.save(tmp_path / "a.pt")
    back = DQNAgent.load(tmp_path / "a.pt", env.observation_space, env.action_space)
    assert back.replay.frames.dtype == np.float32
    for a in (agent, back):  # the same next update from the same replay draw
        a.act(obs)
    assert agent.learn() == back.learn()
    for x, y in zip(agent.averaged.parameters(), back.averaged.parameters(), strict=True):
        assert torch.equal(x, y)


def test_greedy_acting_reads_the_averaged_weights_and_exploring_the_online_ones():
    agent, env = make(policy_average=0.01, learning_starts=10, batch_size=8)
    run(agent, env, 80)
    online, averaged = agent.online.state_dict(), agent.averaged.state_dict()
    assert any(not torch.equal(online[k], averaged[k]) for k in online)
    obs = np.array([0.25, 0.875], np.float32)
    x = torch.from_numpy(obs[None])
    with torch.no_grad():
        want = int(agent.averaged(x)[0].argmax())
    assert agent.act(obs, greedy=True) == want
    agent.average.tau = 1.0  # a Polyak weight of 1: the copy is the online net after an update
    agent.learn()
    for k, v in agent.online.state_dict().items():
        assert torch.equal(agent.averaged.state_dict()[k], v)


def test_updates_per_step_is_the_replay_ratio_and_answers_a_stop():
    agent, env = make(updates_per_step=3, learning_starts=10, batch_size=8)
    run(agent, env, 20, learn=False)
    agent.learn()
    assert agent.updates == 3
    agent.stop_requested = lambda: True
    with pytest.raises(UpdatesStopped, match="after 1 of agent.updates_per_step=3"):
        agent.learn()
