"""The DQN's averaged net (agent.policy_average) on pixels: averaged weights with BatchNorm
running statistics of their own activations, never read by training."""

from __future__ import annotations

import pytest
import torch

from pixelreach.dqn import DQNAgent, DQNConfig

from .fake_env import DotLineEnv
from .test_agent import run


def make(**cfg) -> tuple[DQNAgent, DotLineEnv]:
    env = DotLineEnv()
    cfg = {"replay_size": 500, "learning_starts": 20, "batch_size": 8, **cfg}
    return DQNAgent(env.observation_space, env.action_space, DQNConfig(**cfg), seed=0), env


def norms(net) -> list[torch.nn.BatchNorm2d]:
    return [m for m in net.modules() if isinstance(m, torch.nn.BatchNorm2d)]


@pytest.mark.parametrize("components", [{}, {"frame_stack": 2, "n_step": 3, "augment_shift": 2}])
def test_the_averaged_nets_statistics_are_of_its_own_activations(components):
    agent, env = make(policy_average=0.1, **components)
    run(agent, env, 60)
    before = [bn.running_mean.clone() for bn in norms(agent.averaged)]
    seen = []
    statistics = agent.averaged.trunk_statistics
    agent.averaged.trunk_statistics = lambda x: (seen.append(x), statistics(x))
    agent.averaged.eval()  # as acting greedily leaves it
    agent.learn()
    # By hand: the update's frames through the averaged weights' first conv, as BatchNorm
    # folds a train-mode batch's channel means into its running mean (momentum 0.1).
    (x,) = seen  # one pass through the averaged trunk per update
    assert x.shape[0] == agent.cfg.batch_size
    with torch.no_grad():
        conv1 = agent.averaged.trunk.conv1(x)
    want = 0.9 * before[0] + 0.1 * conv1.mean(dim=(0, 2, 3))
    torch.testing.assert_close(norms(agent.averaged)[0].running_mean, want)
    online = norms(agent.online)[0].running_mean
    assert not torch.allclose(norms(agent.averaged)[0].running_mean, online)
    assert not agent.averaged.training  # left in the acting mode it was in


def test_training_is_the_same_with_the_evaluation_net_or_without():
    plain, env_a = make()
    averaged, env_b = make(policy_average=0.1)
    _, a = run(plain, env_a, 80)
    _, b = run(averaged, env_b, 80)
    assert a == b  # every update's loss and mean Q
    for x, y in zip(*(m.online.state_dict().values() for m in (plain, averaged)), strict=True):
        assert torch.equal(x, y)
    assert not torch.equal(averaged.averaged.trunk.conv1.weight, averaged.online.trunk.conv1.weight)
