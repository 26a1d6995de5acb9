"""agent=dqn_original: the original agent's quirks as OriginalConfig switches on a subclass of
the fixed DQN, all on by default; off, they are the DQN itself."""

import copy
import dataclasses
import inspect
import math

import numpy as np
import pytest
import torch

from pixelreach.dqn import DQNAgent, DQNConfig, OriginalConfig, OriginalDQNAgent, build
from pixelreach.dqn.loss import TDLoss
from pixelreach.dqn.original import QUIRKS, SWITCHES
from pixelreach.env.config import EnvConfig
from tests.golden.trajectories import AGENT_CONFIGS

from .fake_env import DotLineEnv
from .test_agent import hand_batch, make_agent, run
from .test_agent import test_same_seed_same_agent_and_global_torch_rng_untouched as same_seed
from .test_checkpoint import lockstep

# Every switch of the original at the fixed agent's value.
FIXED = {**dict.fromkeys(QUIRKS, False), "scale_input": True, "original_accuracy": False}


def make_original(seed: int = 0, env=None, **cfg) -> OriginalDQNAgent:
    """agent=dqn_original with every switch off but those in ``cfg``."""
    env = env or DotLineEnv()
    cfg = {"replay_size": 500, **FIXED, **cfg}
    return OriginalDQNAgent(
        env.observation_space, env.action_space, OriginalConfig(**cfg), seed=seed
    )


def seeded_run(steps: int = 14, original: bool = False, **cfg) -> tuple[list[int], list, DQNAgent]:
    """The actions, learn() results and the agent after ``steps`` seeded training steps
    (``original``: of agent=dqn_original, switches off but those in ``cfg``)."""
    env = DotLineEnv()
    make = make_original if original else make_agent
    agent = make(seed=3, env=env, batch_size=4, seq_len=3, **cfg)
    actions = []
    act = agent.act
    agent.act = lambda obs, greedy=False: actions.append(act(obs, greedy)) or actions[-1]
    _, results = run(agent, env, steps, seed=2)
    return actions, results, agent


@pytest.mark.parametrize("name", list(AGENT_CONFIGS))
def test_the_original_with_every_switch_off_is_the_dqn(name):
    """Bit for bit, on one machine: the subclass's hooks at the fixed values are the DQN's."""
    cfg = AGENT_CONFIGS[name]
    actions, results, agent = seeded_run(**cfg)
    off_actions, off_results, off_agent = seeded_run(original=True, **cfg)
    assert type(off_agent) is OriginalDQNAgent and off_agent.updates > 0
    assert (actions, results) == (off_actions, off_results)
    for p, q in zip(agent.online.parameters(), off_agent.online.parameters(), strict=True):
        assert torch.equal(p, q)


def test_the_switches_are_the_originals_by_default_and_must_be_bools():
    cfg = OriginalConfig()
    assert all(getattr(cfg, name) for name in QUIRKS) and not cfg.scale_input
    assert cfg.allow_random and cfg.original_accuracy
    for name in SWITCHES:
        with pytest.raises(ValueError, match=f"{name}='false' must be a bool"):
            OriginalConfig(**{name: "false"}).validate()


def test_the_dqn_has_none_of_the_switches():
    assert not {f.name for f in dataclasses.fields(DQNConfig)} & set(SWITCHES)
    with pytest.raises(TypeError):
        DQNConfig(lazy_head=True)
    # act, its hooks, the feed, the loss and the network builder name no switch
    hooked = (DQNAgent.act, DQNAgent._explores, DQNAgent._acting_net, DQNAgent.observe, TDLoss)
    source = "".join(inspect.getsource(f) for f in (*hooked, build.online_network))
    assert not [name for name in SWITCHES if name in source]


def test_a_quirk_is_not_combined_with_a_later_component():
    with pytest.raises(ValueError, match=r"^agent.lazy_head=True \(an original quirk\) is not"):
        OriginalConfig(dueling=True).validate("agent.")
    make_original(dueling=True, n_step=2)  # all off: the DQN's components are all there


def test_acting_in_batch_norm_train_mode_needs_batch_norm():
    with pytest.raises(ValueError, match=r"^agent.bn_train_acting=True needs agent.batch_norm"):
        OriginalConfig(bn_train_acting=True, batch_norm=False).validate("agent.")
    OriginalConfig(bn_train_acting=True).validate("agent.")


@pytest.mark.parametrize("obs, named", [("pixels", True), ("state", False)])
def test_raw_pixels_are_a_divergence_cause_only_when_the_network_sees_pixels(obs, named):
    causes = OriginalDQNAgent.divergence_causes(OriginalConfig(), EnvConfig(obs=obs))
    assert any("0-255 pixels" in cause for cause in causes) is named
    fixed = OriginalConfig(**FIXED, grad_clip="none")
    assert OriginalDQNAgent.divergence_causes(fixed, EnvConfig(obs=obs)) == [
        "gradients are not clipped (agent.grad_clip=none)"
    ]


def test_allow_random_false_is_always_greedy():
    env = DotLineEnv()
    agent = make_original(env=env, eps_start=1.0, eps_end=1.0, allow_random=False)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    greedy = agent.act(obs, greedy=True)
    assert agent.epsilon == 0.0
    assert all(agent.act(obs) == greedy for _ in range(50))
    assert agent.steps == 50


def test_the_lazy_head_is_seeded_and_leaves_the_global_rng_alone():
    same_seed(lambda **kw: make_original(lazy_head=True, **kw))


def test_lazy_head_never_trains_the_head_or_lstm_and_inits_like_torch_0_3():
    for use_lstm in (False, True):
        env = DotLineEnv()
        agent = make_original(
            env=env, lazy_head=True, use_lstm=use_lstm, lstm_size=8, batch_size=4, seq_len=3
        )
        net = agent.online
        lazy = {n: p for n, p in net.named_parameters() if n.startswith(("head.", "lstm."))}
        assert ("lstm.weight_ih" in lazy) == use_lstm
        in_optimizer = {id(p) for g in agent.optimizer.param_groups for p in g["params"]}
        assert in_optimizer == {id(p) for n, p in net.named_parameters() if n not in lazy}
        # PyTorch 0.3's ranges: Linear ±1/sqrt(fan_in), LSTMCell ±1/sqrt(hidden), weights and
        # biases alike; the many weights fill most of their range
        bound = {"head": 1 / math.sqrt(net.head.in_features), "lstm": 1 / math.sqrt(8)}
        for name, p in lazy.items():
            b = bound[name.split(".")[0]]
            assert p.abs().max() <= b, name
            assert p.numel() < 32 or p.abs().max() > 0.8 * b, name
        before = {n: p.detach().clone() for n, p in net.named_parameters()}
        run(agent, env, 20)
        assert agent.updates > 0
        changed = {n for n, p in net.named_parameters() if not torch.equal(p, before[n])}
        assert not changed & set(lazy)
        assert {"trunk.conv1.weight", "trunk.conv3.weight", "trunk.bn3.weight"} <= changed


class OriginalBookkeeping:
    """The original's next_action / next_reward state handling, transcribed (frames only)."""

    def __init__(self):
        self.last_state = self.curr_state = self.last_diff = self.curr_diff = None
        self.last_action = None
        self.memory = []

    def next_action(self, state, action):
        if self.curr_state is not None:
            self.last_state = self.curr_state
        if self.curr_diff is not None:
            self.last_diff = self.curr_diff
        self.curr_state = state
        self.last_action = action  # select_action(curr_state)
        if self.last_state is not None:
            self.curr_diff = (self.last_state, state)  # state - last_state

    def next_reward(self, reward, end_episode):
        ready = self.last_diff is not None and self.curr_diff is not None
        if ready and self.last_action is not None:
            self.memory.append((self.last_state, self.last_action, self.curr_state, reward))
        if end_episode:
            self.last_state = self.curr_state = self.last_action = None
            self.curr_diff = self.last_diff = None


def stored(agent: DQNAgent) -> list[tuple]:
    b = agent.replay.sample(len(agent.replay))
    rows = zip(b["obs"], b["action"], b["next_obs"], b["reward"], b["terminated"], strict=True)
    return [
        (int(s[0, 0, 0]), int(a), int(s2[0, 0, 0]), float(r), bool(d)) for s, a, s2, r, d in rows
    ]


def named(k: int) -> np.ndarray:
    return np.full((32, 32, 3), k, np.uint8)


def test_late_transitions_store_the_originals_tuples_by_hand():
    agent = make_original(late_transitions=True)
    # Episode 1 (frames 1..6), terminated at step 5: steps 1-2 are never stored, steps 3-5
    # store (s_{t-1}, a_t, s_t, r_t), and step 5's tuple comes twice, the copy terminated.
    agent.begin_episode(named(1))
    for t, (a, r) in enumerate([(0, 0.1), (1, 0.2), (0, 0.3), (1, 0.4), (0, 1.0)], start=1):
        agent.observe(a, r, named(t + 1), terminated=t == 5, truncated=False)
    # Episode 2 (frames 11..13), terminated at step 2: nothing at all.
    agent.begin_episode(named(11))
    agent.observe(1, 0.5, named(12), False, False)
    agent.observe(1, 1.0, named(13), True, False)
    # Episode 3 (frames 21..24), truncated at step 3: one tuple, no duplicate, not terminated.
    agent.begin_episode(named(21))
    for t in (1, 2, 3):
        agent.observe(t % 2, 0.25 * t, named(21 + t), False, t == 3)
    expected = [
        (2, 0, 3, np.float32(0.3), False),
        (3, 1, 4, np.float32(0.4), False),
        (4, 0, 5, 1.0, False),
        (4, 0, 5, 1.0, True),
        (22, 1, 23, 0.75, False),
    ]
    assert sorted(stored(agent)) == sorted(expected)
    # Frames stay stored once except the duplicate's copies (episode 1: 2..5 and 4, 5 again).
    used = agent.replay.episode >= 0
    assert sorted(agent.replay.frames[used][:, 0, 0, 0].tolist()) == [2, 3, 4, 4, 5, 5, 22, 23]


def test_late_transitions_match_the_originals_bookkeeping_over_random_episodes():
    env = DotLineEnv(max_steps=6)
    agent = make_original(env=env, late_transitions=True, eps_start=1.0, eps_end=1.0)
    original = OriginalBookkeeping()
    obs, _ = env.reset(seed=4)
    agent.begin_episode(obs)
    for _ in range(80):
        action = agent.act(obs)
        original.next_action(obs.tobytes(), action)
        obs, reward, terminated, truncated, _ = env.step(action)
        agent.observe(action, reward, obs, terminated, truncated)
        original.next_reward(reward, truncated)  # the step's own reward; a timeout ends here
        if terminated:  # a collision's reward: a second message that ends the episode
            original.next_reward(reward, True)
        if terminated or truncated:
            obs, _ = env.reset()
            agent.begin_episode(obs)
    b = agent.replay.sample(len(agent.replay))
    ours = sorted(
        (s.tobytes(), int(a), s2.tobytes(), float(r))
        for s, a, s2, r in zip(b["obs"], b["action"], b["next_obs"], b["reward"], strict=True)
    )
    assert sorted(original.memory) == ours
    assert b["terminated"].sum() > 0  # some wins, each stored twice


def test_bootstrap_terminal_bootstraps_terminated_transitions_too():
    batch = hand_batch(np.random.default_rng(3))
    assert batch["terminated"].any()
    for quirk in (False, True):
        agent = make_original(gamma=0.9, bootstrap_terminal=quirk)
        agent.online.eval()
        _, _, target = agent.td_loss(batch)
        with torch.no_grad():
            next_max = agent.online(agent._input(batch["next_obs"]))[0].max(1).values
        done = torch.from_numpy(batch["terminated"]).float()
        reward = torch.from_numpy(batch["reward"])
        expected = reward + 0.9 * next_max * (1 if quirk else 1 - done)
        torch.testing.assert_close(target, expected)
    assert next_max.abs().min() > 1e-4  # so the two versions differ on every terminated row


def test_bn_train_acting_normalises_the_acting_frame_by_its_own_statistics():
    with pytest.raises(ValueError, match="OriginalConfig.bn_train_acting"):
        make_original(bn_train_acting=True)  # 32x32: the last conv map is 1x1
    env = DotLineEnv(size=40)  # last conv map 2x2
    agent = make_original(env=env, bn_train_acting=True, eps_start=0.0, eps_end=0.0)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    bn1 = agent.online.trunk.bn1
    for _ in range(3):
        mean_before = bn1.running_mean.clone()
        with torch.no_grad():  # the frame's own statistics, as train mode computes them
            frame_mean = agent.online.trunk.conv1(agent._input(obs[None])).mean(dim=(0, 2, 3))
        agent.act(obs)
        assert agent.online.training
        torch.testing.assert_close(bn1.running_mean, 0.9 * mean_before + 0.1 * frame_mean)
    agent.act(obs, greedy=True)  # evaluation too: the original had no other mode
    assert agent.online.training


def test_lstm_greedy_only_advances_the_state_on_greedy_steps_and_trains_from_zero():
    env = DotLineEnv()
    agent = make_original(
        env=env, use_lstm=True, lstm_greedy_only=True, lstm_size=8, eps_start=1.0, eps_end=1.0
    )
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    agent.act(obs)  # a random step: no forward pass, no state
    assert agent._hidden is None
    agent.cfg.eps_start = agent.cfg.eps_end = 0.0
    agent.act(obs)  # a greedy step
    h1 = agent._hidden[0].clone()
    agent.act(obs)
    assert not torch.equal(agent._hidden[0], h1)
    h2 = agent._hidden[0].clone()
    agent.cfg.eps_start = agent.cfg.eps_end = 1.0
    for _ in range(3):
        agent.act(obs)
        assert torch.equal(agent._hidden[0], h2)
    # Training: single transitions (no sequences), each from a zero state.
    run(agent, env, 30, learn=False)
    agent.replay.sample_sequences = None  # would raise if called
    assert agent.learn() is not None
    batch = agent.replay.sample(6)
    agent.online.eval()
    _, q_sa, target = agent.td_loss(batch)
    with torch.no_grad():
        for i in range(6):
            q, _ = agent.online(agent._input(batch["obs"][i][None]), None)
            q_next, _ = agent.online(agent._input(batch["next_obs"][i][None]), None)
            done = float(batch["terminated"][i])
            torch.testing.assert_close(q_sa[i], q[0, batch["action"][i]])
            expected = batch["reward"][i] + 0.9 * (1 - done) * q_next.max()
            torch.testing.assert_close(target[i], expected.float())


@pytest.mark.parametrize("use_lstm", [False, True])
def test_the_original_agent_trains_and_resumes_exactly(tmp_path, use_lstm):
    """Every quirk on at once, mid-episode save and load, then lockstep with the original."""
    env = DotLineEnv(size=40)
    cfg = OriginalConfig(replay_size=200, batch_size=4, use_lstm=use_lstm)  # all on
    agent = OriginalDQNAgent(env.observation_space, env.action_space, cfg, seed=5)
    obs, results = run(agent, env, 40, seed=3)
    assert agent.updates > 0 and all(np.isfinite(r["loss"]) for r in results if r)
    path = tmp_path / "agent.pt"
    agent.save(path)
    env_clone = copy.deepcopy(env)
    clone = OriginalDQNAgent.load(path, env.observation_space, env.action_space)
    assert clone.cfg == agent.cfg
    lockstep(agent, clone, env, env_clone, obs, obs.copy(), 20)
    for p, q in zip(agent.online.parameters(), clone.online.parameters(), strict=True):
        assert torch.equal(p, q)
