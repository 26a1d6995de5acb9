"""The speed switches: channels_last, fused Adam, bf16 autocast and the LSTM's burn-in."""

import pytest
import torch

from pixelreach.dqn import DQNConfig
from pixelreach.dqn.config import SPEED_SWITCHES
from pixelreach.dqn.network import QNetwork
from tests.golden.trajectories import AGENT_CONFIGS

from .fake_env import DotLineEnv
from .test_agent import make_agent, run, sequence_loss_by_hand
from .test_learning import Greedy, success_rate
from .test_quirks import seeded_run


def test_only_the_exact_speed_switch_is_on_by_default_and_all_must_be_bools():
    cfg = DQNConfig()
    on = {name for name in SPEED_SWITCHES if getattr(cfg, name)}
    assert on == {"channels_last"} and cfg.burn_in == 0
    for name in SPEED_SWITCHES:
        with pytest.raises(ValueError, match=f"^{name}=.* must be a bool"):
            DQNConfig(**{name: "false"}).validate()


@pytest.mark.parametrize(
    "cfg, match",
    [
        ({"use_lstm": True, "seq_len": 4, "burn_in": 4}, "burn_in"),
        ({"use_lstm": True, "burn_in": -1}, "burn_in"),
        ({"burn_in": 2}, "burn_in=2 needs use_lstm"),
        ({"fused_optimizer": True}, "fused_optimizer=True needs optimizer Adam"),
    ],
)
def test_validate_rejects_bad_speed_settings(cfg, match):
    with pytest.raises(ValueError, match=match):
        DQNConfig(**cfg).validate()


EXACT_CASES = {
    **AGENT_CONFIGS,
    "lstm-burn-in": {"use_lstm": True, "lstm_size": 8, "burn_in": 1},  # sliced frames
    "stack-dueling": {"frame_stack": 2, "dueling": True},
}


@pytest.mark.parametrize("name", list(EXACT_CASES))
def test_channels_last_changes_nothing(name):
    # The frames already reach the first conv in channels_last layout, so the convolutions run
    # the same kernels either way; only the per-call weight reorder goes.
    cfg = EXACT_CASES[name]
    actions, results, agent = seeded_run(**cfg, channels_last=False)
    cl_actions, cl_results, cl_agent = seeded_run(**cfg, channels_last=True)
    assert not agent.online.trunk.conv1.weight.is_contiguous(memory_format=torch.channels_last)
    assert (actions, results) == (cl_actions, cl_results)
    for p, q in zip(agent.online.parameters(), cl_agent.online.parameters(), strict=True):
        assert torch.equal(p, q)
    conv = cl_agent.online.trunk.conv1.weight
    assert conv.is_contiguous(memory_format=torch.channels_last)


def test_channels_last_agent_saves_and_resumes(tmp_path):
    env = DotLineEnv()
    agent = make_agent(env=env, channels_last=True, target_update=3, batch_size=4)
    run(agent, env, 12)
    agent.save(tmp_path / "a.pt")
    again = type(agent).load(tmp_path / "a.pt", env.observation_space, env.action_space)
    for p, q in zip(agent.online.parameters(), again.online.parameters(), strict=True):
        assert torch.equal(p, q)
    assert again.online.trunk.conv2.weight.is_contiguous(memory_format=torch.channels_last)


def test_fused_adam_steps_like_foreach_adam():
    # Same weights, same batch, one step: the two kernels differ in rounding only. (Over more
    # steps Adam turns rounding-level gradients into steps of about lr, so no tolerance holds.)
    env = DotLineEnv()
    agents = [
        make_agent(env=env, optimizer="Adam", lr=1e-3, batch_size=4, fused_optimizer=fused)
        for fused in (False, True)
    ]
    run(agents[0], env, 8, learn=False)
    agents[1].online.load_state_dict(agents[0].online.state_dict())
    batch = agents[0].replay.sample(4)
    for agent in agents:
        agent.online.train()
        agent.td_loss(batch)[0].backward()
        agent.optimizer.step()
    for p, q in zip(agents[0].online.parameters(), agents[1].online.parameters(), strict=True):
        torch.testing.assert_close(p, q, atol=1e-6, rtol=1e-5)


@pytest.mark.parametrize("use_lstm", [False, True])
def test_bf16_update_is_close_to_fp32_and_keeps_fp32_weights(use_lstm):
    env = DotLineEnv()
    agents = [
        make_agent(env=env, bf16=bf16, use_lstm=use_lstm, batch_size=4, seq_len=3, burn_in=0)
        for bf16 in (False, True)
    ]
    run(agents[0], env, 6, learn=False)
    batch = agents[0].replay.sample(4) if not use_lstm else agents[0].replay.sample_sequences(4, 3)
    agents[1].online.load_state_dict(agents[0].online.state_dict())
    losses = []
    for agent in agents:
        agent.online.train()
        loss, q_sa, target = agent.td_loss(batch)
        assert loss.dtype == q_sa.dtype == target.dtype == torch.float32
        losses.append(loss.item())
    assert losses[1] == pytest.approx(losses[0], rel=0.05, abs=1e-3)
    assert all(p.dtype == torch.float32 for p in agents[1].online.parameters())


@pytest.mark.parametrize(
    "cfg",
    [
        pytest.param(DQNConfig(replay_size=3000, bf16=True), marks=pytest.mark.slow),
        pytest.param(
            DQNConfig(replay_size=3000, use_lstm=True, seq_len=8, burn_in=4, batch_size=4),
            marks=pytest.mark.slow,
        ),
    ],
    ids=["bf16", "lstm-burn-in"],
)
def test_speed_settings_still_learn_the_fake_env(cfg):
    # The same bar as the defaults' learning test (test_learning.py).
    env = DotLineEnv()
    from pixelreach.dqn import DQNAgent

    agent = DQNAgent(env.observation_space, env.action_space, cfg, seed=0)
    run(agent, env, 1800 if not cfg.use_lstm else 1200, seed=1)
    assert success_rate(env, Greedy(agent)) >= 0.9


# -- burn-in ---------------------------------------------------------------------------------------
def test_burn_in_state_then_sequence_equals_one_pass_in_eval_mode():
    torch.manual_seed(0)
    net = QNetwork((3, 32, 32), 3, use_lstm=True, lstm_size=8).eval()
    x = torch.rand(2, 5, 3, 32, 32)
    keep = torch.tensor([[0.0, 1.0, 1.0, 1.0, 1.0], [0.0, 0.0, 0.0, 1.0, 1.0]])
    with torch.no_grad():
        whole = net.sequence_q(x, keep)
        hidden = net.sequence_state(x[:, :2], keep[:, :2])
        rest = net.sequence_q(x[:, 2:], keep[:, 2:], hidden)
    torch.testing.assert_close(rest, whole[:, 2:])
    # A burn-in that is all padding leaves the zero state: the row starts afresh.
    assert not hidden[0][1].any() and not hidden[1][1].any()


def _burn_in_agent(burn_in: int, **cfg):
    env = DotLineEnv(max_steps=3)  # short episodes: many sequences need left padding
    agent = make_agent(
        env=env, use_lstm=True, seq_len=5, lstm_size=8, gamma=0.9, burn_in=burn_in, **cfg
    )
    run(agent, env, 40, learn=False)
    return agent


def test_burn_in_loss_covers_only_the_steps_after_it():
    b = 2
    agent = _burn_in_agent(b)
    batch = agent.replay.sample_sequences(6, 5)
    assert not batch["mask"].all()
    agent.online.eval()  # batch-independent BatchNorm, so frame-by-frame runs must agree
    _, q_sa, target = agent.td_loss(batch)
    expected_q, expected_target = sequence_loss_by_hand(agent, batch, gamma=0.9, burn_in=b)
    assert len(q_sa) == batch["mask"][:, b:].sum()
    torch.testing.assert_close(q_sa, expected_q, atol=1e-5, rtol=1e-4)
    torch.testing.assert_close(target, expected_target, atol=1e-5, rtol=1e-4)
    # Rewards and actions inside the burn-in do not enter the loss.
    changed = {k: v.copy() for k, v in batch.items()}
    changed["reward"][:, :b] += 5.0
    changed["action"][:, :b] = 1 - changed["action"][:, :b]
    assert agent.td_loss(changed)[0].item() == agent.td_loss(batch)[0].item()


@pytest.mark.parametrize("target_update", [0, 5])
def test_burn_in_frames_run_without_gradient(target_update):
    b, seq_len, batch_size = 2, 5, 4
    agent = _burn_in_agent(b, batch_size=batch_size, target_update=target_update)
    calls = []
    agent.online.trunk.register_forward_hook(
        lambda module, args, out: calls.append((args[0].shape[0], torch.is_grad_enabled()))
    )
    assert agent.learn() is not None
    # One no-grad trunk pass over the burn-in frames, one grad pass over the other L + 1 - b.
    assert calls == [(batch_size * b, False), (batch_size * (seq_len + 1 - b), True)]
