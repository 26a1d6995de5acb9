import pytest

from pixelreach.dqn import DQNConfig, epsilon_at


def test_defaults_are_the_reports_and_valid():
    cfg = DQNConfig()
    assert cfg.validate() is cfg
    assert (cfg.optimizer, cfg.lr, cfg.replay_size, cfg.batch_size, cfg.gamma) == (
        "RMSprop",
        0.01,
        10000,
        8,
        0.9,
    )
    assert (cfg.eps_start, cfg.eps_end, cfg.eps_decay) == (0.9, 0.05, 200)
    assert cfg.target_update == 0 and not cfg.double_dqn and cfg.grad_clip == "value"


@pytest.mark.parametrize(
    "field, value",
    [
        ("lr", 0.0),
        ("lr", -1e-3),
        ("lr", float("nan")),
        ("batch_size", 0),
        ("replay_size", 0),
        ("lstm_size", 0),
        ("seq_len", -1),
        ("eps_decay", 0),
        ("gamma", 1.5),
        ("gamma", -0.1),
        ("eps_start", 1.1),
        ("eps_end", -0.01),
        ("optimizer", "SGD"),
        ("grad_clip", "clamp"),
        ("grad_clip_value", 0.0),
        ("target_update", -1),
        ("learning_starts", -5),
    ],
)
def test_validate_rejects_bad_value_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        DQNConfig(**{field: value}).validate()


def test_validate_rejects_batch_larger_than_replay():
    with pytest.raises(ValueError, match="batch_size"):
        DQNConfig(batch_size=64, replay_size=32).validate()


def test_grad_clip_value_is_free_when_clipping_is_off():
    DQNConfig(grad_clip="none", grad_clip_value=0.0).validate()


@pytest.mark.parametrize(
    "steps, expected", [(0, 0.9), (200, 0.3627), (500, 0.1198), (1000, 0.0557)]
)
def test_epsilon_formula_matches_the_original(steps, expected):
    assert epsilon_at(steps, 0.9, 0.05, 200) == pytest.approx(expected, abs=5e-4)


def test_epsilon_decays_monotonically_to_end():
    values = [epsilon_at(s, 0.9, 0.05, 200) for s in range(0, 5000, 50)]
    assert all(a > b for a, b in zip(values[:-1], values[1:], strict=True))
    assert values[-1] == pytest.approx(0.05, abs=1e-9)


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("lr", -1e-3, "agent.lr=-0.001 must be > 0"),
        ("lr", float("inf"), "agent.lr=inf must be a finite number"),
        ("lr", 1e300, "agent.lr=1e+300 must be <= 3.4e38, the largest float32"),
        ("eps_end", 0.95, "agent.eps_end=0.95 must be <= agent.eps_start=0.9 (epsilon decays"),
        ("learning_starts", 10001, "agent.learning_starts=10001 must not exceed agent.replay_s"),
        ("gamma", float("nan"), "agent.gamma=nan must be a finite number"),
        ("eps_decay", float("inf"), "agent.eps_decay=inf must be a finite number"),
        ("batch_size", 0, "agent.batch_size=0 must be a whole number >= 1"),
        ("optimizer", "SGD", "agent.optimizer='SGD' must be one of RMSprop, Adam"),
        ("grad_clip_value", float("nan"), "agent.grad_clip_value=nan must be a finite number"),
    ],
)
def test_messages_are_the_one_format_with_the_callers_prefix(field, value, message):
    with pytest.raises(ValueError) as err:
        DQNConfig(**{field: value}).validate("agent.")
    assert str(err.value).startswith(message)


def test_nan_is_refused_even_where_clipping_is_off():
    with pytest.raises(ValueError, match="grad_clip_value=nan"):
        DQNConfig(grad_clip="none", grad_clip_value=float("nan")).validate()


@pytest.mark.parametrize("obs", ["pixels", "state"])
def test_unclipped_gradients_are_a_divergence_cause(obs):
    from pixelreach.dqn.agent import DQNAgent
    from pixelreach.env.config import EnvConfig

    assert DQNAgent.divergence_causes(DQNConfig(), EnvConfig(obs=obs)) == []
    unclipped = DQNAgent.divergence_causes(DQNConfig(grad_clip="none"), EnvConfig(obs=obs))
    assert unclipped == ["gradients are not clipped (agent.grad_clip=none)"]
