import gymnasium as gym
import numpy as np
import pytest
import torch
import torch.nn.functional as F

from pixelreach.dqn import DQNAgent, DQNConfig, epsilon_at
from pixelreach.rl import td_target

from .fake_env import DotLineEnv


def make_agent(seed: int = 0, env: gym.Env | None = None, **cfg) -> DQNAgent:
    env = env or DotLineEnv()
    cfg.setdefault("replay_size", 500)
    return DQNAgent(env.observation_space, env.action_space, DQNConfig(**cfg), seed=seed)


def run(agent: DQNAgent, env: gym.Env, steps: int, learn: bool = True, seed: int = 0):
    obs, _ = env.reset(seed=seed)
    agent.begin_episode(obs)
    results = []
    for _ in range(steps):
        action = agent.act(obs)
        obs, reward, terminated, truncated, _ = env.step(action)
        agent.observe(action, reward, obs, terminated, truncated)
        if learn:
            results.append(agent.learn())
        if terminated or truncated:
            obs, _ = env.reset()
            agent.begin_episode(obs)
    return obs, results


def bn_stats(net) -> list[torch.Tensor]:
    return [b.clone() for name, b in net.named_buffers()]


def hand_batch(rng: np.random.Generator, n: int = 4) -> dict[str, np.ndarray]:
    return {
        "obs": rng.integers(0, 256, (n, 32, 32, 3), dtype=np.uint8),
        "action": rng.integers(0, 2, n),
        "reward": np.array([1.0, 1.0, -0.5, 0.25][:n], np.float32),
        "next_obs": rng.integers(0, 256, (n, 32, 32, 3), dtype=np.uint8),
        "terminated": np.array([True, False, True, False][:n]),
    }


def test_rejects_non_image_or_non_discrete_spaces():
    box = gym.spaces.Box(0, 255, (32, 32, 3), np.uint8)
    with pytest.raises(ValueError):
        DQNAgent(box, gym.spaces.Box(-1, 1, (2,)), DQNConfig())
    with pytest.raises(ValueError):
        DQNAgent(gym.spaces.Box(0, 1, (32, 32, 3), np.float32), gym.spaces.Discrete(2))
    with pytest.raises(ValueError, match="lr"):
        DQNAgent(box, gym.spaces.Discrete(2), DQNConfig(lr=0))


def test_epsilon_follows_the_schedule_over_episodes():
    env = DotLineEnv()
    agent = make_agent(env=env)
    assert agent.epsilon == pytest.approx(0.9)
    run(agent, env, 250, learn=False)  # ~20 episodes; steps are never reset
    assert agent.steps == 250
    assert agent.epsilon == pytest.approx(epsilon_at(250, 0.9, 0.05, 200))
    obs, _ = env.reset(seed=1)
    agent.begin_episode(obs)
    for _ in range(5):
        agent.act(obs, greedy=True)  # evaluation does not advance the schedule
    assert agent.steps == 250


def test_exploration_rate_matches_epsilon():
    env = DotLineEnv()
    agent = make_agent(env=env, eps_start=0.5, eps_end=0.5)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    greedy = agent.act(obs, greedy=True)
    same = sum(agent.act(obs) == greedy for _ in range(2000))
    assert same / 2000 == pytest.approx(0.75, abs=0.04)  # 1 - ε + ε/2


def test_td_target_masks_terminated_only():
    reward = torch.tensor([1.0, 1.0])
    next_value = torch.tensor([2.0, 2.0])
    target = td_target(reward, torch.tensor([True, False]), next_value, 0.9)
    assert target.tolist() == pytest.approx([1.0, 2.8])


def test_loss_on_a_hand_made_batch_bootstraps_only_non_terminated():
    agent = make_agent(gamma=0.9)
    batch = hand_batch(np.random.default_rng(0))
    agent.online.eval()  # deterministic BatchNorm so the test can recompute the values
    loss, q_sa, target = agent.td_loss(batch)
    with torch.no_grad():
        q = agent.online(agent._input(batch["obs"]))[0]
        next_max = agent.online(agent._input(batch["next_obs"]))[0].max(1).values
    assert q_sa.shape == target.shape == (4,)  # no (B,1) vs (B,) broadcast to B x B
    torch.testing.assert_close(q_sa, q[torch.arange(4), torch.from_numpy(batch["action"])])
    expected = torch.tensor([1.0, 1.0 + 0.9 * next_max[1], -0.5, 0.25 + 0.9 * next_max[3]])
    torch.testing.assert_close(target, expected)
    assert next_max.abs().min() > 1e-4  # bootstrapping is visible in the target
    torch.testing.assert_close(loss, F.smooth_l1_loss(q_sa, expected))


def test_truncated_steps_are_stored_as_bootstrapping():
    env = DotLineEnv(max_steps=3)
    agent = make_agent(env=env, eps_start=0.0, eps_end=0.0)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    frame = obs.copy()
    agent.observe(1, 0.0, frame, terminated=False, truncated=True)
    agent.begin_episode(frame)
    agent.observe(0, 1.0, frame, terminated=True, truncated=False)
    b = agent.replay.sample(2)
    assert sorted(zip(b["action"].tolist(), b["terminated"].tolist(), strict=True)) == [
        (0, True),
        (1, False),
    ]


def test_every_parameter_is_optimised_and_changes_including_head_and_lstm():
    """Regression for the original: its lazily built head/LSTM were not in the optimizer."""
    for use_lstm in (False, True):
        env = DotLineEnv()
        agent = make_agent(env=env, use_lstm=use_lstm, batch_size=4, seq_len=4, lr=1e-3)
        in_optimizer = {id(p) for g in agent.optimizer.param_groups for p in g["params"]}
        named = dict(agent.online.named_parameters())
        assert {id(p) for p in named.values()} == in_optimizer
        before = {n: p.detach().clone() for n, p in named.items()}
        run(agent, env, 30)
        assert agent.updates > 0
        unchanged = [n for n, p in named.items() if torch.equal(p, before[n])]
        assert unchanged == []
        assert ("lstm.weight_ih" in named) == use_lstm


def test_acting_uses_batchnorm_eval_mode_and_batch_of_one():
    env = DotLineEnv()  # 32x32: the last conv map is 1x1, so train-mode BN at batch 1 would fail
    agent = make_agent(env=env, eps_start=0.0, eps_end=0.0, batch_size=4)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    stats = bn_stats(agent.online)
    for _ in range(10):
        agent.act(obs)
    assert not agent.online.training
    assert all(torch.equal(a, b) for a, b in zip(stats, bn_stats(agent.online), strict=True))
    run(agent, env, 10)  # learning runs BatchNorm in train mode: the stats move
    assert agent.updates > 0
    assert not all(torch.equal(a, b) for a, b in zip(stats, bn_stats(agent.online), strict=True))


def test_lstm_acting_state_advances_on_random_steps_and_resets_per_episode():
    env = DotLineEnv()
    agent = make_agent(env=env, use_lstm=True, eps_start=1.0, eps_end=1.0)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    assert agent._hidden is None
    agent.act(obs)  # a random action (ε = 1) still advances the state
    h1 = agent._hidden[0].clone()
    agent.act(obs)
    assert not torch.equal(agent._hidden[0], h1)
    agent.begin_episode(obs)
    assert agent._hidden is None
    agent.act(obs, greedy=True)
    stored = len(agent.replay.frames[agent.replay.episode >= 0])
    rng_state = agent.rng.bit_generator.state
    agent.begin_greedy_episode()  # evaluation episodes: fresh state, nothing stored, no rng draws
    assert agent._hidden is None
    agent.act(obs, greedy=True)
    assert agent._hidden is not None
    assert len(agent.replay.frames[agent.replay.episode >= 0]) == stored
    assert agent.rng.bit_generator.state == rng_state


def test_learning_waits_for_a_batch_and_learning_starts():
    env = DotLineEnv()
    agent = make_agent(env=env, batch_size=8, learning_starts=20)
    _, results = run(agent, env, 30)
    assert results[:19] == [None] * 19  # steps 1..19 < learning_starts
    assert all(isinstance(r, dict) for r in results[19:])
    assert set(results[-1]) == {"loss", "q_mean", "encoder_live"}  # frames: the trunk's too
    assert agent.updates == 11
    agent = make_agent(env=env, batch_size=8)
    _, results = run(agent, env, 10)
    assert results[:7] == [None] * 7 and results[7] is not None  # 8 stored transitions


def test_target_network_is_frozen_between_hard_syncs():
    env = DotLineEnv()
    agent = make_agent(env=env, target_update=3, batch_size=4)
    assert all(not p.requires_grad for p in agent.target.parameters())
    in_optimizer = {id(p) for g in agent.optimizer.param_groups for p in g["params"]}
    assert not in_optimizer & {id(p) for p in agent.target.parameters()}
    initial = {k: v.clone() for k, v in agent.target.state_dict().items()}
    obs, _ = run(agent, env, 5)  # 2 updates (from the 4th step on)
    assert agent.updates == 2
    for name, p in agent.target.named_parameters():
        assert torch.equal(p, initial[name])
    assert not torch.equal(agent.online.head.weight, agent.target.head.weight)
    run(agent, env, 1, seed=1)  # the 3rd update syncs
    assert agent.updates == 3
    online = agent.online.state_dict()
    assert all(torch.equal(v, online[k]) for k, v in agent.target.state_dict().items())


def test_without_target_network_the_online_net_bootstraps():
    agent = make_agent(target_update=0)
    assert agent.target is None
    agent.online.eval()
    batch = hand_batch(np.random.default_rng(1))
    _, _, target = agent.td_loss(batch)
    with torch.no_grad():
        v = agent.online(agent._input(batch["next_obs"]))[0].max(1).values
    torch.testing.assert_close(target[1], 1.0 + 0.9 * v[1])


def test_double_dqn_lets_online_choose_and_target_evaluate():
    batch = hand_batch(np.random.default_rng(2))
    targets = {}
    for double in (False, True):
        agent = make_agent(target_update=1000, double_dqn=double, gamma=0.5)
        with torch.no_grad():  # Q_target = -Q_online: the two nets disagree on every argmax
            agent.target.head.weight.neg_()
            agent.target.head.bias.neg_()
        agent.online.eval()
        agent.target.eval()
        _, _, targets[double] = agent.td_loss(batch)
        with torch.no_grad():
            q_online = agent.online(agent._input(batch["next_obs"]))[0]
            q_target = agent.target(agent._input(batch["next_obs"]))[0]
        pick = q_online.argmax(1) if double else q_target.argmax(1)
        v = q_target[torch.arange(4), pick]
        reward = torch.from_numpy(batch["reward"])
        done = torch.from_numpy(batch["terminated"]).float()
        torch.testing.assert_close(targets[double], reward + 0.5 * (1 - done) * v)
    assert not torch.equal(targets[False], targets[True])  # the choice mattered


@pytest.mark.parametrize("use_lstm", [False, True])
def test_double_dqn_with_target_trains_and_syncs(use_lstm):
    env = DotLineEnv()
    agent = make_agent(
        env=env, target_update=5, double_dqn=True, use_lstm=use_lstm, batch_size=4, seq_len=3
    )
    _, results = run(agent, env, 23)
    losses = [r["loss"] for r in results if r is not None]
    assert len(losses) == agent.updates == 20 and all(np.isfinite(losses))
    online = agent.online.state_dict()
    assert all(torch.equal(v, online[k]) for k, v in agent.target.state_dict().items())


@pytest.mark.parametrize("mode, bound", [("value", 1e-3), ("norm", 1e-3)])
def test_gradients_are_clipped(mode, bound):
    env = DotLineEnv()
    agent = make_agent(env=env, grad_clip=mode, grad_clip_value=bound, batch_size=4)
    seen = []
    step = agent.optimizer.step

    def spy(*args, **kwargs):
        grads = [p.grad for p in agent.online.parameters() if p.grad is not None]
        if mode == "value":
            seen.append(max(g.abs().max().item() for g in grads))
        else:
            seen.append(torch.linalg.vector_norm(torch.stack([g.norm() for g in grads])).item())
        return step(*args, **kwargs)

    agent.optimizer.step = spy
    run(agent, env, 10)
    assert seen and max(seen) <= bound * (1 + 1e-4)
    assert max(seen) > bound / 10  # the clip was active, not a vanishing gradient


def test_same_seed_same_agent_and_global_torch_rng_untouched(make=None):
    """``make``: another agent maker (test_quirks.py's lazy head has an init of its own)."""
    make = make or make_agent
    env = DotLineEnv()
    torch.manual_seed(42)
    expected = torch.rand(1)
    torch.manual_seed(42)
    a = make(seed=7, env=env)
    assert torch.equal(torch.rand(1), expected)
    b = make(seed=7, env=env)
    c = make(seed=8, env=env)
    assert torch.equal(a.online.head.weight, b.online.head.weight)
    assert not torch.equal(a.online.head.weight, c.online.head.weight)
    _, ra = run(a, env, 20)
    _, rb = run(b, env, 20)
    assert ra == rb


def test_lstm_loss_replays_each_sequence_from_a_zero_state():
    env = DotLineEnv(max_steps=3)  # short episodes: many sequences need left padding
    agent = make_agent(env=env, use_lstm=True, seq_len=5, lstm_size=8, gamma=0.9)
    run(agent, env, 40, learn=False)
    batch = agent.replay.sample_sequences(6, 5)
    assert not batch["mask"].all()
    agent.online.eval()  # batch-independent BatchNorm, so frame-by-frame runs must agree
    _, q_sa, target = agent.td_loss(batch)
    expected_q, expected_target = sequence_loss_by_hand(agent, batch, gamma=0.9)
    torch.testing.assert_close(q_sa, expected_q, atol=1e-5, rtol=1e-4)
    torch.testing.assert_close(target, expected_target, atol=1e-5, rtol=1e-4)


def sequence_loss_by_hand(agent, batch, gamma: float, burn_in: int = 0):
    """Q(s, a) and the target of every loss step of a sequence batch, frame by frame from a zero
    LSTM state at each sequence's first real frame; the first ``burn_in`` steps build the state
    only."""
    expected_q, expected_target = [], []
    with torch.no_grad():
        for row in range(len(batch["mask"])):
            hidden = None
            for j in np.flatnonzero(batch["mask"][row]):
                q, hidden = agent.online(agent._input(batch["obs"][row, j][None]), hidden)
                if j < burn_in:
                    continue
                q_next, _ = agent.online(agent._input(batch["next_obs"][row, j][None]), hidden)
                expected_q.append(q[0, batch["action"][row, j]])
                done = float(batch["terminated"][row, j])
                reward = batch["reward"][row, j]
                expected_target.append(reward + gamma * (1 - done) * q_next.max())
    return torch.stack(expected_q), torch.stack(expected_target).float()
