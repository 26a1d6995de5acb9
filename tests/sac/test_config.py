import math

import pytest

from pixelreach.sac import SACConfig, TD3Config
from pixelreach.sac.config import OffPolicyConfig


def test_defaults_are_the_papers_and_valid():
    sac, td3 = SACConfig(), TD3Config()
    assert sac.validate() is sac and td3.validate() is td3
    for cfg in (sac, td3):
        assert (cfg.lr, cfg.batch_size, cfg.gamma, cfg.tau) == (3e-4, 256, 0.99, 0.005)
        assert cfg.hidden_sizes == (256, 256) and cfg.replay_size == 10**6
        assert cfg.updates_per_step == 1
    assert sac.autotune and sac.target_entropy is None and sac.alpha_init == 1.0
    assert (td3.policy_noise, td3.noise_clip, td3.policy_delay, td3.exploration_noise) == (
        0.2,
        0.5,
        2,
        0.1,
    )


NAN, INF = math.nan, math.inf


@pytest.mark.parametrize(
    "cls, field, value, message",
    [
        (SACConfig, "tau", 1.5, "tau=1.5 must be in (0, 1]"),
        (SACConfig, "tau", 0.0, "tau=0.0 must be in (0, 1]"),
        (TD3Config, "tau", NAN, "tau=nan must be a finite number"),
        (SACConfig, "lr", 0.0, "lr=0.0 must be > 0"),
        (SACConfig, "lr", NAN, "lr=nan must be a finite number"),
        (TD3Config, "lr", INF, "lr=inf must be a finite number"),
        (SACConfig, "lr", "0.1", "lr='0.1' must be a finite number"),
        (SACConfig, "gamma", 1.01, "gamma=1.01 must be in [0.0, 1.0]"),
        (SACConfig, "gamma", -INF, "gamma=-inf must be a finite number"),
        (SACConfig, "batch_size", 0, "batch_size=0 must be a whole number >= 1"),
        (SACConfig, "batch_size", 2.0, "batch_size=2.0 must be a whole number >= 1"),
        (SACConfig, "replay_size", 0, "replay_size=0 must be a whole number >= 1"),
        (SACConfig, "lr", 1e39, "lr=1e+39 must be <= 3.4e38, the largest float32"),
        (TD3Config, "learning_starts", 10**6 + 1, "learning_starts=1000001 must be <= replay_size"),
        (SACConfig, "learning_starts", -1, "learning_starts=-1 must be a whole number >= 0"),
        (SACConfig, "updates_per_step", 0, "updates_per_step=0 must be a whole number >= 1"),
        (SACConfig, "hidden_sizes", (), "hidden_sizes=() must be a non-empty list of"),
        (SACConfig, "hidden_sizes", (64, 0), "hidden_sizes=(64, 0) must be a non-empty"),
        (SACConfig, "alpha_init", 0.0, "alpha_init=0.0 must be in (0, 1000000.0]"),
        (SACConfig, "alpha_init", 1e300, "alpha_init=1e+300 must be in (0, 1000000.0]"),
        (SACConfig, "target_entropy", 1e4, "target_entropy=10000.0 must be in [-1000.0, 1000.0]"),
        (SACConfig, "alpha_init", NAN, "alpha_init=nan must be a finite number"),
        (SACConfig, "alpha_lr", 0.0, "alpha_lr=0.0 must be > 0"),
        (SACConfig, "alpha_lr", 1e39, "alpha_lr=1e+39 must be <= 3.4e38, the largest float32"),
        (SACConfig, "target_entropy", NAN, "target_entropy=nan must be a finite number"),
        (SACConfig, "target_entropy", -INF, "target_entropy=-inf must be a finite number"),
        (SACConfig, "log_std_min", NAN, "log_std_min=nan must be a finite number"),
        (SACConfig, "log_std_max", -25.0, "log_std_max=-25.0 must be in [-20.0, 20.0]"),
        (SACConfig, "log_std_max", -20.0, "log_std_max=-20.0 must be > log_std_min=-20.0"),
        (SACConfig, "log_std_min", -1e3, "log_std_min=-1000.0 must be in [-20.0, 20.0]"),
        (SACConfig, "autotune", 1, "autotune=1 must be a bool"),
        (TD3Config, "policy_noise", -0.1, "policy_noise=-0.1 must be in [0.0, 2.0]"),
        (TD3Config, "noise_clip", 1e300, "noise_clip=1e+300 must be in [0.0, 2.0]"),
        (TD3Config, "noise_clip", INF, "noise_clip=inf must be a finite number"),
        (TD3Config, "policy_delay", 0, "policy_delay=0 must be a whole number >= 1"),
        (TD3Config, "exploration_noise", NAN, "exploration_noise=nan must be a finite number"),
    ],
)
def test_validate_names_the_field_value_and_bound(cls, field, value, message):
    with pytest.raises(ValueError) as err:
        cls(**{field: value}).validate()
    assert str(err.value).startswith(message)
    assert str(err.value).startswith(f"{field}={value!r} ")


def test_batch_larger_than_replay_is_refused():
    with pytest.raises(ValueError, match=r"^batch_size=64 must be <= replay_size=32$"):
        OffPolicyConfig(batch_size=64, replay_size=32).validate()


@pytest.mark.parametrize(
    "field, value",
    [("gamma", 0.0), ("gamma", 1.0), ("tau", 1.0), ("learning_starts", 0), ("hidden_sizes", [8])],
)
def test_validate_accepts_the_bounds_edges(field, value):
    SACConfig(**{field: value}).validate()
    TD3Config(policy_noise=0.0, noise_clip=0.0, exploration_noise=0.0).validate()
