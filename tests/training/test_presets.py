"""Every preset shipped in pixelreach/conf composes and validates, alone and in its group."""

from importlib import resources

import pytest
from hydra import compose, initialize_config_module
from omegaconf import open_dict

from pixelreach.env.registry import CONTROLS, REWARDS
from pixelreach.training import agents
from pixelreach.training.config import Config, register, validate

CONF = resources.files("pixelreach.conf")


def presets(group: str) -> list[str]:
    return sorted(
        p.name.removesuffix(".yaml") for p in (CONF / group).iterdir() if p.name.endswith(".yaml")
    )


def agent_choice(kind: str) -> str:
    """``agent=<kind>`` with a control mode and an observation that agent takes."""
    cls = agents.AGENTS[kind]
    control = next(c for c in CONTROLS if CONTROLS[c].actions == cls.actions)
    return f"agent={kind} env.control={control} env.obs={cls.observations[0]}"


def compose_cfg(*overrides: str):
    register()
    with initialize_config_module(config_module="pixelreach.conf", version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=True)


@pytest.mark.parametrize(
    "override",
    [f"+experiment={n}" for n in presets("experiment")]
    + [f"objective={n}" for n in presets("objective")]
    + [f"reward={n}" for n in presets("reward")]
    + [f"cameras={n}" for n in presets("cameras")]
    + [agent_choice(n) for n in agents.kinds()]
    + [f"+quirks={n}" for n in presets("quirks")]
    + [f"+components={n}" for n in presets("components")]
    + [f"+learner={n}" for n in presets("learner")]
    + [f"+student={n}" for n in presets("student")],
)
def test_every_preset_composes_and_validates(override):
    cfg = compose_cfg(*override.split())
    with open_dict(cfg):
        del cfg["hydra"]  # composed only to prove the preset's hydra/ overrides exist
    typed = validate(cfg)
    assert isinstance(typed, Config)
    group, _, name = override.split()[0].lstrip("+").partition("=")
    if group in ("objective", "reward"):
        assert getattr(typed.env, group) == name
    if group == "cameras":
        assert (typed.env.camera2 is not None) == (name != "side")  # side_<second camera>
    if group == "agent":
        assert typed.agent.kind == name
    if group == "learner":  # not the report's: Adam, Double DQN with a target network
        assert typed.agent.optimizer == "Adam" and typed.agent.double_dqn
        assert typed.agent.target_update > 0 and typed.agent.lr == typed.lr
    if group == "student":  # the template's agent, the template's reward or the port's own
        port, _, objective = name.rpartition("_")
        assert typed.env.reward in ("linear", port) and typed.agent.lazy_head
        assert typed.env.objective == objective


def test_the_groups_are_all_there():
    assert presets("objective") == ["arm", "gripper"]
    assert sorted(presets("cameras")) == ["side", "side_top", "side_top_close", "side_wrist"]
    assert set(presets("reward")) == set(REWARDS)  # a YAML per registered mode, no other
    assert {"debug", "report", "lr_study", "tune", "original", "quirks"} <= set(
        presets("experiment")
    )
    assert agents.kinds() == ("dqn", "dqn_original", "sac", "td3")  # the registry, no YAML
    assert presets("learner") == ["adam_ddqn"]
    assert {"all", "none"} <= set(presets("quirks")) and {"all", "none"} <= set(
        presets("components")
    )
