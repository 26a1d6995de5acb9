"""Every default is declared once, in its dataclass: the YAML files that compose the defaults
repeat none of them, and two checks of one bound agree."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from pixelreach.env.config import EnvConfig
from pixelreach.training import agents
from pixelreach.training.config import Config

CONF = Path(__file__).resolve().parents[1] / "pixelreach" / "conf"


def leaves(node, prefix=""):
    for key, value in node.items():
        if isinstance(value, dict):
            yield from leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def declared(schema: type, dotted: str):
    """The default the dataclasses declare for a dotted key, or KeyError."""
    head, _, rest = dotted.partition(".")
    field = {f.name: f for f in dataclasses.fields(schema)}[head]
    default = field.default_factory() if field.default is dataclasses.MISSING else field.default
    if not rest:
        return default
    return declared(type(default), rest)


def schema_for(path: Path) -> type:
    """The schema a file's keys are under: evaluate's, or train's with the default agent."""
    if path.name == "evaluate.yaml":
        from pixelreach.training.evaluate import EvalConfig

        return EvalConfig

    @dataclasses.dataclass
    class Top(Config):
        agent: agents.config_class(agents.DEFAULT) = dataclasses.field(
            default_factory=agents.config_class(agents.DEFAULT)
        )

    return Top


@pytest.mark.parametrize(
    "path", [CONF / "config.yaml", CONF / "evaluate.yaml"], ids=lambda p: p.name
)
def test_the_files_that_compose_the_defaults_repeat_none(path):
    data = OmegaConf.to_container(OmegaConf.load(path), resolve=False)
    data.pop("defaults", None)
    repeated = []
    for key, value in leaves(data):
        if isinstance(value, str) and value.startswith("${"):
            continue  # an interpolation ties two keys; it declares no number
        try:
            if declared(schema_for(path), key) == value:
                repeated.append(f"{key}: {value}")
        except KeyError:
            pass  # a key of no schema: Hydra's or the validation's business
    assert repeated == []


def test_the_test_sees_a_repeated_default(tmp_path):
    repeat = tmp_path / "config.yaml"
    repeat.write_text("seed: 0\nenv:\n  max_steps: 100\nagent:\n  lr: 0.01\n")
    data = OmegaConf.to_container(OmegaConf.load(repeat))
    hits = [k for k, v in leaves(data) if declared(schema_for(repeat), k) == v]
    assert hits == ["seed", "env.max_steps", "agent.lr"]


@pytest.mark.parametrize("kind", agents.kinds())
def test_the_learning_rate_is_each_agents_own_declared_default(kind):
    from hydra import compose, initialize_config_module

    from pixelreach.env.registry import CONTROLS
    from pixelreach.training.config import register, validate

    cls = agents.AGENTS[kind]
    control = next(c for c in CONTROLS if CONTROLS[c].actions == cls.actions)
    overrides = [f"agent={kind}", f"env.control={control}", f"env.obs={cls.observations[0]}"]
    register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        cfg = validate(compose("config", overrides=overrides))
    assert cfg.lr == cfg.agent.lr == declared(cls.config_cls, "lr")
    assert Config.lr is None  # the top-level key holds no number of its own


@pytest.mark.parametrize("key", ["width", "height"])
def test_the_camera_and_the_rendered_view_share_their_pixel_bounds(key):
    from pixelreach.camera.view import MAX_PIXELS, MIN_PIXELS

    for value, ok in ((MIN_PIXELS, True), (MIN_PIXELS - 1, False), (MAX_PIXELS, True),
                      (MAX_PIXELS + 1, False)):  # fmt: skip
        for kwargs in ({"camera": {"width": value, "height": value}}, {"render_size": value}):
            if ok:
                EnvConfig(**kwargs).validate()
            else:
                with pytest.raises(ValueError):
                    EnvConfig(**kwargs).validate()
