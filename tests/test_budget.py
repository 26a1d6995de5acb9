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
    """A machine of fixed figures: 8 GiB available, 100 GFLOP/s, 0.3 ms a network update."""
    monkeypatch.setattr(budget, "available_memory_bytes", lambda: 8 * 2**30)
    monkeypatch.setattr(budget, "machine_flops", lambda: 1e11)
    monkeypatch.setattr(budget, "update_seconds", lambda: 3e-4)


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


# The round-2 case a fast CPU accepted: a million updates of a 32-wide SAC a step, each of which
# costs a fraction of a millisecond however few its operations (10 minutes a step on a Zen 5).
PATHOLOGICAL = [
    "+experiment=debug_sac",
    "agent.updates_per_step=1000000",
    "agent.learning_starts=0",
    "train.episodes=1",
]
SMALLEST, LARGEST = "debug_sac", "reach_sac_pixels"  # by their estimate, of every preset


def faster(monkeypatch, flops: float = 1.0, update: float = 1.0) -> None:
    """This machine's own figures, measured, then scaled: ``flops`` times the matrix-multiply
    speed, the network update's cost divided by ``update``."""
    speed, each = budget.machine_flops(), budget.update_seconds()
    monkeypatch.setattr(budget, "machine_flops", lambda: speed * flops)
    monkeypatch.setattr(budget, "update_seconds", lambda: each / update)


def refusal(overrides: list[str]) -> str | None:
    from pixelreach.cli import checks

    try:
        checks.config_of(overrides)
    except checks.Refused as err:
        return str(err)
    return None


@pytest.mark.parametrize("flops", [1.0, 10.0], ids=["measured", "matmul 10x faster"])
def test_a_million_small_updates_a_step_are_refused_for_their_fixed_cost(monkeypatch, flops):
    faster(monkeypatch, flops=flops)
    line = refusal(PATHOLOGICAL)
    assert line is not None and "\n" not in line
    assert line.startswith("bad config: agent.updates_per_step=1000000 makes one agent step's")
    assert "2,000,000 network updates at this machine's measured" in line
    # the operations alone are under the bound, even at the measured speed: the updates refuse
    ops = float(line.split(" floating-point")[0].rsplit(" ", 1)[1])
    assert ops / (budget.machine_flops()) < 60


def test_a_cpu_much_faster_than_this_one_still_refuses_it(machine, monkeypatch):
    """1 TFLOP/s and a tenth of a millisecond an update: four times the Zen 5's."""
    monkeypatch.setattr(budget, "machine_flops", lambda: 1e12)
    monkeypatch.setattr(budget, "update_seconds", lambda: 1e-4)
    line = refusal(PATHOLOGICAL)
    assert line is not None and "an estimated 201 s: 2,000,000 network updates" in line, line


@pytest.mark.parametrize("preset", [SMALLEST, LARGEST])
@pytest.mark.parametrize("speed", [1.0, 10.0, 0.1], ids=["measured", "10x faster", "10x slower"])
def test_the_smallest_and_largest_presets_are_accepted_on_any_cpu(monkeypatch, preset, speed):
    faster(monkeypatch, flops=speed, update=speed)
    assert refusal([f"+experiment={preset}"]) is None


def test_a_network_updates_cost_is_measured_on_one_thread_without_touching_the_seed():
    import torch

    threads, state = torch.get_num_threads(), torch.get_rng_state()
    budget.update_seconds.cache_clear()
    each = budget.update_seconds()
    assert 1e-6 < each < 0.1  # microseconds to a few milliseconds on any CPU of this century
    assert torch.get_num_threads() == threads and torch.equal(torch.get_rng_state(), state)
