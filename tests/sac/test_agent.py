import math
import random

import gymnasium as gym
import numpy as np
import pytest
import torch

from pixelreach.rl.stacks import row_batch
from pixelreach.sac import SACAgent, TD3Agent, TD3Config
from pixelreach.sac import td3 as td3_module

from .common import AGENTS, make_agent, run
from .point_env import PointGoalEnv

KINDS = sorted(AGENTS)


@pytest.mark.parametrize("agent_cls", [SACAgent, TD3Agent])
def test_rejects_spaces_it_cannot_handle(agent_cls):
    box = gym.spaces.Box(-1, 1, (4,), np.float32)
    with pytest.raises(ValueError, match="Box\\(-1, 1\\) action"):
        agent_cls(box, gym.spaces.Discrete(3))
    with pytest.raises(ValueError, match="Box\\(-1, 1\\) action"):
        agent_cls(box, gym.spaces.Box(-2, 2, (2,), np.float32))
    with pytest.raises(ValueError, match=r"float32 Box state or uint8 \(H, W, C\) Box frames"):
        agent_cls(gym.spaces.Box(0, 255, (4,), np.uint8), gym.spaces.Box(-1, 1, (2,)))


def test_rejects_the_other_algorithms_config_and_bad_values():
    env = PointGoalEnv()
    with pytest.raises(ValueError, match="needs a SACConfig"):
        SACAgent(env.observation_space, env.action_space, TD3Config())
    with pytest.raises(ValueError, match="^tau=2.0 must be in"):
        TD3Agent(env.observation_space, env.action_space, TD3Config(tau=2.0))


def test_defaults_build_the_papers_networks():
    env = PointGoalEnv()
    agent = SACAgent(env.observation_space, env.action_space)
    widths = agent.critic.widths  # each of the twin critics: they are stacked layer by layer
    assert widths == [256, 256, 1] and agent.target_entropy == -2.0
    assert agent.exploration == pytest.approx(1.0)


@pytest.mark.parametrize("kind", KINDS)
def test_learn_waits_for_learning_starts_and_a_batch(kind):
    env = PointGoalEnv()
    agent = make_agent(kind, env, learning_starts=30, batch_size=16)
    _, results = run(agent, env, 40)
    assert results[:29] == [None] * 29  # steps 1..29 < learning_starts
    assert all(r is not None for r in results[29:])
    assert agent.updates == 11
    keys = {"loss", "q_mean"} | ({"actor_loss", "alpha", "entropy"} if kind == "sac" else set())
    assert keys <= set(results[-1]) and all(np.isfinite(v) for v in results[-1].values())


@pytest.mark.parametrize("kind", KINDS)
def test_batch_larger_than_learning_starts_waits_for_the_batch(kind):
    env = PointGoalEnv()
    agent = make_agent(kind, env, learning_starts=0, batch_size=16)
    _, results = run(agent, env, 20)
    assert results[:15] == [None] * 15 and results[15] is not None


@pytest.mark.parametrize("kind", KINDS)
def test_uniform_random_actions_until_learning_starts(kind):
    env = PointGoalEnv()
    agent = make_agent(kind, env, learning_starts=5, seed=3)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    actions = [agent.act(obs) for _ in range(8)]
    assert all(a.shape == (2,) and a.dtype == np.float32 for a in actions)
    assert all(np.all(np.abs(a) <= 1) for a in actions)
    uniform = np.random.Generator(np.random.PCG64(3))
    for a in actions[:5]:
        assert np.array_equal(a, uniform.uniform(-1, 1, 2).astype(np.float32))
    assert agent.steps == 8


@pytest.mark.parametrize("kind", KINDS)
def test_greedy_acting_is_deterministic_and_changes_no_counter_or_rng(kind):
    env = PointGoalEnv()
    agent = make_agent(kind, env)
    obs, _ = run(agent, env, 30)
    steps, updates, rng = agent.steps, agent.updates, agent.rng.bit_generator.state
    gen = agent.generator.get_state()
    first = agent.act(obs, greedy=True)
    assert all(np.array_equal(first, agent.act(obs, greedy=True)) for _ in range(5))
    assert (agent.steps, agent.updates) == (steps, updates)
    assert agent.rng.bit_generator.state == rng and torch.equal(agent.generator.get_state(), gen)
    assert not np.array_equal(agent.act(obs), first)  # exploring adds noise
    assert agent.steps == steps + 1


@pytest.mark.parametrize("kind", KINDS)
def test_global_random_state_is_untouched(kind):
    random.seed(1)
    np.random.seed(1)
    torch.manual_seed(1)
    states = random.getstate(), np.random.get_state()[1].copy(), torch.get_rng_state()
    env = PointGoalEnv()
    agent = make_agent(kind, env)
    run(agent, env, 40)
    assert random.getstate() == states[0]
    assert np.array_equal(np.random.get_state()[1], states[1])
    assert torch.equal(torch.get_rng_state(), states[2])


@pytest.mark.parametrize("kind", KINDS)
def test_same_seed_same_agent_other_seed_other_weights(kind):
    a, b, c = make_agent(kind, seed=4), make_agent(kind, seed=4), make_agent(kind, seed=5)
    pa, pb, pc = (list(x.actor.parameters()) for x in (a, b, c))
    assert all(torch.equal(x, y) for x, y in zip(pa, pb, strict=True))
    assert not torch.equal(pa[0], pc[0])


@pytest.mark.parametrize("kind", KINDS)
def test_targets_start_as_copies_and_are_not_trained(kind):
    agent = make_agent(kind)
    pairs = [(agent.critic, agent.critic_target)]
    if kind == "td3":
        pairs.append((agent.actor, agent.actor_target))
    for online, target in pairs:
        for p, q in zip(online.parameters(), target.parameters(), strict=True):
            assert torch.equal(p, q) and not q.requires_grad


def test_observe_stores_terminated_but_not_truncated_as_the_bootstrap_mask():
    env = PointGoalEnv()
    agent = make_agent("sac", env)
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    action = agent.act(obs)
    nxt = obs + 0.1
    agent.observe(action, -1.0, nxt, terminated=False, truncated=True)
    with pytest.raises(RuntimeError, match="begin_episode"):  # the episode is over
        agent.observe(action, -1.0, nxt, terminated=False, truncated=False)
    agent.begin_episode(nxt)
    agent.observe(action, -2.0, nxt + 0.1, terminated=True, truncated=False)
    buf = agent.replay
    rows = row_batch(buf, 0, 1, 1, agent.cfg.gamma, slots=buf.row_slots())
    assert len(buf) == 2 and rows["terminated"].tolist() == [False, True]
    assert np.array_equal(rows["obs"][0], obs) and np.array_equal(rows["next_obs"][0], nxt)
    assert np.array_equal(rows["obs"][1], nxt) and np.array_equal(rows["action"][0], action)


def test_sac_exploration_is_alpha_and_is_tuned():
    env = PointGoalEnv()
    agent = make_agent("sac", env, alpha_init=0.5, lr=1e-2)
    assert agent.exploration == pytest.approx(0.5)
    _, results = run(agent, env, 60)
    assert agent.exploration != pytest.approx(0.5)
    assert results[-1]["alpha"] == pytest.approx(agent.exploration, rel=0.1)
    fixed = make_agent("sac", env, alpha_init=0.5, autotune=False)
    run(fixed, env, 60)
    assert fixed.exploration == pytest.approx(0.5)


def test_sac_alpha_lr_paces_the_temperature_alone():
    # log alpha moves by about its Adam rate per update while the entropy is above target, so a
    # tenth of the rate moves it a tenth as far; the networks keep lr either way
    env = PointGoalEnv()
    steps = []
    for alpha_lr in (None, 1e-3):
        agent = make_agent("sac", env, lr=1e-2, alpha_lr=alpha_lr, target_entropy=-20.0)
        assert agent.actor_optimizer.param_groups[0]["lr"] == 1e-2
        run(agent, env, 30)
        steps.append(abs(math.log(agent.exploration)))
    assert steps[1] == pytest.approx(steps[0] / 10, rel=0.2)


def test_td3_exploration_is_the_noise_std():
    env = PointGoalEnv()
    agent = make_agent("td3", env, exploration_noise=0.3, learning_starts=0)
    assert agent.exploration == 0.3
    obs, _ = env.reset(seed=0)
    agent.begin_episode(obs)
    mean = agent.act(obs, greedy=True)
    assert np.all(np.abs(mean) < 0.3)  # away from +-1, so few noisy actions are clipped
    noisy = np.stack([agent.act(obs) for _ in range(4000)])
    assert np.all(np.abs(noisy) <= 1)
    assert noisy.mean(axis=0) == pytest.approx(mean, abs=0.03)
    assert noisy.std(axis=0) == pytest.approx([0.3, 0.3], rel=0.05)


def test_td3_delays_the_actor_and_the_targets(monkeypatch):
    env = PointGoalEnv()
    agent = make_agent("td3", env, policy_delay=3, learning_starts=16, batch_size=16)
    original, seen = td3_module.target_policy_noise, []

    def recording_noise(shape, std, clip, generator, device="cpu"):
        noise = original(shape, std, clip, generator, device)
        seen.append((std, clip, noise.abs().max().item()))
        return noise

    monkeypatch.setattr(td3_module, "target_policy_noise", recording_noise)
    obs, _ = run(agent, env, 16, learn=False)
    actor_before = [p.clone() for p in agent.actor.parameters()]
    target_before = [p.clone() for p in agent.critic_target.parameters()]
    outs, moved = [], []
    for _ in range(3):
        obs, out = run(agent, env, 1, obs=obs)
        outs += out
        moved.append(
            not torch.equal(next(agent.actor.parameters()), actor_before[0])
            or not torch.equal(next(agent.critic_target.parameters()), target_before[0])
        )
    assert ["actor_loss" in o for o in outs] == [False, False, True]
    assert moved == [False, False, True]  # the actor and the targets wait for update 3
    assert agent.updates == 3 and len(seen) == 3
    assert all(s[:2] == (0.2, 0.5) and s[2] <= 0.5 for s in seen)


def test_updates_per_step_runs_several_updates_per_call():
    env = PointGoalEnv()
    agent = make_agent("sac", env, updates_per_step=3, learning_starts=16, batch_size=16)
    run(agent, env, 18)
    assert agent.updates == 9  # 3 calls x 3


@pytest.mark.parametrize("kind", KINDS)
def test_begin_greedy_episode_is_a_no_op_and_obs_of_any_shape_work(kind):
    agent_cls, cfg_cls = AGENTS[kind]
    obs_space = gym.spaces.Box(-1, 1, (2, 3), np.float32)
    action_space = gym.spaces.Box(-1, 1, (2, 1), np.float32)
    cfg = cfg_cls(hidden_sizes=(8,), batch_size=4, learning_starts=0, replay_size=50)
    agent = agent_cls(obs_space, action_space, cfg)
    agent.begin_greedy_episode()
    obs = np.zeros((2, 3), np.float32)
    agent.begin_episode(obs)
    for _ in range(6):
        action = agent.act(obs)
        assert action.shape == (2, 1)
        agent.observe(action, 0.0, obs, False, False)
        out = agent.learn()
    assert out is not None and np.isfinite(out["loss"])
