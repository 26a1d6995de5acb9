"""The pixel encoder's trunk: a ReLU trunk can die whole, a leaky one cannot, and the agents
report the fraction of the trunk that is alive."""

import pytest
import torch

from pixelreach.rl.frames import live_fraction
from pixelreach.sac.config import SACConfig
from pixelreach.sac.encoder import PixelEncoder

from .common import AGENTS, make_agent, run
from .point_env import PixelPointEnv

KINDS = sorted(AGENTS)


def dead_encoder(activation: str) -> PixelEncoder:
    """An encoder whose last conv is pushed below 0 for every frame in [0, 1], as a trunk that
    has died looks."""
    torch.manual_seed(0)
    encoder = PixelEncoder((6, 64, 64), 8, activation)
    with torch.no_grad():
        encoder.trunk.conv3.bias.fill_(-100.0)
    return encoder


@pytest.mark.parametrize("activation", ["relu", "leaky_relu"])
def test_a_relu_trunk_below_zero_is_dead_and_a_leaky_one_still_learns(activation):
    encoder = dead_encoder(activation)
    frames = torch.rand(4, 6, 64, 64, generator=torch.Generator().manual_seed(1))
    hidden = encoder.hidden(frames)
    assert live_fraction(hidden).item() == 0.0  # no output above 0, in either
    features = encoder.project(hidden)
    features.square().sum().backward()
    first_grad = encoder.trunk.conv1.weight.grad
    if activation == "relu":  # one constant for every frame, and no gradient back
        assert torch.equal(features, features[:1].expand_as(features))
        assert first_grad is None or not first_grad.any()
    else:  # the frames still differ in the features, and the first conv still gets a gradient
        assert (features - features[0]).abs().max() > 1e-5
        assert first_grad.abs().max() > 0


def test_the_activation_is_the_trunks_own_and_bounded():
    assert isinstance(PixelEncoder((3, 64, 64), 8).trunk.relu1, torch.nn.ReLU)
    leaky = PixelEncoder((3, 64, 64), 8, "leaky_relu").trunk
    assert all(isinstance(getattr(leaky, f"relu{i}"), torch.nn.LeakyReLU) for i in (1, 2, 3))
    bound = "encoder_activation='tanh' must be one of relu, leaky_relu"
    with pytest.raises(ValueError, match=bound):
        SACConfig(encoder_activation="tanh").validate()


@pytest.mark.parametrize("kind", KINDS)
def test_an_update_from_pixels_reports_the_live_fraction_of_the_trunk(kind):
    env = PixelPointEnv()
    agent = make_agent(kind, env, learning_starts=16, batch_size=8)
    _, results = run(agent, env, 20)
    live = results[-1]["encoder_live"]
    assert 0.0 < live <= 1.0
    with torch.no_grad():
        agent.pixels.encoder.trunk.conv3.bias.fill_(-100.0)
    assert agent.learn()["encoder_live"] == 0.0


@pytest.mark.parametrize("kind", KINDS)
def test_a_default_pixel_agents_trunk_pushed_below_zero_still_learns(kind):
    """The config's default trunk is the leaky one: pushed below 0 from the start, no output
    is live, yet the critic's loss still reaches the first convolution (a ReLU trunk's would
    take exact zeros, which leave a fresh Adam's weights where they are)."""
    env = PixelPointEnv()
    agent = make_agent(kind, env, learning_starts=16, batch_size=8)
    trunk = agent.pixels.encoder.trunk
    with torch.no_grad():
        trunk.conv3.bias.fill_(-100.0)
    first = trunk.conv1.weight.clone()
    _, results = run(agent, env, 20)
    assert [r["encoder_live"] for r in results if r] == [0.0] * 5
    assert (trunk.conv1.weight - first).abs().max() > 0
