"""The preflight's estimate of memory and time: counted from the layers' shapes, refused in one
line naming the key of the largest part, with the estimate and the machine's figure."""

import pytest
from torch import nn

from pixelreach import budget
from pixelreach.checks import ConfigError
from pixelreach.dqn.network import QNetwork
from pixelreach.training.config import Config


def test_a_convolutions_operations_are_counted_from_its_shapes():
    conv = nn.Conv2d(3, 16, kernel_size=5, stride=2)
    assert budget.conv_hw(conv, (64, 64)) == (30, 30)
    # one multiply-add per weight per output pixel: 2 * 3 * 16 * 25 * 30 * 30
    assert budget.forward_flops(nn.Sequential(conv), (64, 64)) == 2_160_000
    assert budget.forward_flops(nn.Linear(800, 4)) == 2 * 800 * 4


def test_the_dqns_feature_size_comes_from_its_convolutions_without_running_them():
    net, params = budget.on_meta(lambda: QNetwork((3, 64, 64), 4))
    assert net.feature_size == 800 and next(net.parameters()).is_meta
    assert params == sum(p.numel() for p in QNetwork((3, 64, 64), 4).parameters())
    with pytest.raises(ValueError, match="too small"):
        QNetwork((3, 28, 28), 4)


@pytest.fixture
def machine(monkeypatch):
    """A machine of fixed figures: 8 GiB available, 100 GFLOP/s."""
    monkeypatch.setattr(budget, "available_memory_bytes", lambda: 8 * 2**30)
    monkeypatch.setattr(budget, "machine_flops", lambda: 1e11)


def test_the_reports_run_fits(machine):
    Config()


@pytest.mark.parametrize(
    "overrides, key",
    [
        (dict(replay_size=10**7), "agent.replay_size=10000000"),  # 10^7 frames of 12 KiB
        (dict(lstm_size=10**5, use_lstm=True), "agent.lstm_size=100000"),
        (dict(frame_stack=100, batch_size=3000, replay_size=3000), "agent.frame_stack=100"),
    ],
)
def test_a_dqn_that_cannot_fit_is_refused_naming_its_largest_part(machine, overrides, key):
    from pixelreach.dqn import DQNConfig

    with pytest.raises(ConfigError) as err:
        Config(agent=DQNConfig(**overrides))
    line = str(err.value)
    assert line.startswith(key) and "GiB" in line and "the 8.0 GiB this machine" in line
    assert "\n" not in line


def test_updates_that_would_take_minutes_a_step_are_refused_with_the_machines_figure(machine):
    from pixelreach.env.config import EnvConfig
    from pixelreach.sac import SACConfig

    torque = EnvConfig(control="torque", obs="state", gamma=0.99)
    Config(lr=3e-4, env=torque, agent=SACConfig(updates_per_step=100))  # ~1 s a step
    with pytest.raises(ConfigError) as err:
        Config(lr=3e-4, env=torque, agent=SACConfig(updates_per_step=10**5))
    line = str(err.value)
    assert line.startswith("agent.updates_per_step=100000 makes one agent step's updates")
    assert "at this machine's measured 100 GFLOP/s (the bound is 60 s a step)" in line


@pytest.mark.parametrize("obs, many", [("pixels", 10**6), ("state", 10**7)])  # over 60 s
def test_the_dqns_replay_ratio_multiplies_its_updates(machine, obs, many):
    from pixelreach.dqn import DQNConfig
    from pixelreach.dqn.footprint import footprint
    from pixelreach.env.config import EnvConfig

    env = EnvConfig(obs=obs)

    def flops(n: int) -> float:
        return sum(p.amount for p in footprint(DQNConfig(updates_per_step=n), env).flops)

    assert flops(many) == pytest.approx(flops(1) * many)
    with pytest.raises(ConfigError, match=rf"^agent.updates_per_step={many} makes one agent"):
        Config(env=env, agent=DQNConfig(updates_per_step=many))


def test_the_machines_speed_is_measured_and_positive():
    import torch

    threads = torch.get_num_threads()
    budget.machine_flops.cache_clear()
    assert budget.machine_flops() > 1e8  # any CPU of this century multiplies faster
    assert torch.get_num_threads() == threads  # timed on one thread, the caller's put back
