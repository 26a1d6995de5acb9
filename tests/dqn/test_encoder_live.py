"""The DQN from pixels reports its conv trunk's live fraction (train/encoder_live), as SAC
does: measured on the update's own pass over s, so a trunk pushed below 0 reports 0."""

import pytest
import torch

from pixelreach.rl.frames import live_fraction

from .fake_env import DotLineEnv, DotLineStateEnv
from .test_agent import make_agent, run


@pytest.mark.parametrize("batch_norm", [False, True])
def test_an_update_from_pixels_reports_the_live_fraction_of_the_trunk(batch_norm):
    env = DotLineEnv()
    agent = make_agent(env=env, batch_size=8, learning_starts=8, batch_norm=batch_norm)
    _, results = run(agent, env, 20)
    assert 0.0 < results[-1]["encoder_live"] <= 1.0
    # Every unit's last pre-activation far below 0, for any frame: with BatchNorm its shift
    # does it (BatchNorm cancels a conv bias), without it the conv's bias.
    with torch.no_grad():
        trunk = agent.online.trunk
        (trunk.bn3.bias if batch_norm else trunk.conv3.bias).fill_(-100.0)
    assert agent.learn()["encoder_live"] == 0.0


def test_the_figure_is_the_live_fraction_of_the_updates_own_batch():
    env = DotLineEnv()
    agent = make_agent(env=env, batch_size=8, learning_starts=8, batch_norm=False)
    run(agent, env, 12)
    state = agent.rng.bit_generator.state
    batch = agent.replay.sample(agent.cfg.batch_size)  # the batch learn() draws next
    agent.rng.bit_generator.state = state
    with torch.no_grad():
        expected = live_fraction(agent.online.trunk(agent.loss.input(batch["obs"]))).item()
    assert agent.learn()["encoder_live"] == expected
    assert agent.rng.bit_generator.state != state  # the draw was learn()'s, not the figure's


def test_a_state_dqn_has_no_trunk_of_frames_to_report():
    env = DotLineStateEnv()
    agent = make_agent(env=env, batch_size=8, learning_starts=8)
    _, results = run(agent, env, 12)
    assert set(results[-1]) == {"loss", "q_mean"}
