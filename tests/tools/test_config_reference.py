"""The configuration reference names every key a user can set, and is never stale."""

from __future__ import annotations

from pathlib import Path

import pytest
from hydra import compose, initialize_config_module
from omegaconf import OmegaConf

from docsgen import config_reference
from pixelreach.env.registry import CONTROLS
from pixelreach.training import agents
from pixelreach.training.config import leaf_keys, register

PAGE = Path(__file__).resolve().parents[2] / "docs" / "config-reference.md"


def documented() -> str:
    return PAGE.read_text()


def composed_keys(*overrides: str) -> list[str]:
    register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        return leaf_keys(compose("config", overrides=list(overrides)))


def test_every_leaf_key_of_the_default_config_is_on_the_page():
    keys = composed_keys()
    assert len(keys) > 100
    assert [k for k in keys if f"`{k}`" not in documented()] == []


@pytest.mark.parametrize("kind", agents.kinds())
def test_every_key_of_each_agent_is_on_the_page(kind):
    cls = agents.AGENTS[kind]
    control = next(c for c in CONTROLS if CONTROLS[c].actions == cls.actions)
    keys = composed_keys(
        f"agent={kind}", f"env.control={control}", f"env.obs={cls.observations[0]}"
    )
    section = documented().split(f"`agent={kind}`", 1)[1].split("\n## ", 1)[0]
    missing = [k for k in keys if k.startswith("agent.") and f"`{k}`" not in section]
    assert missing == []


def test_every_key_of_evaluate_is_on_the_page():
    from pixelreach.training.evaluate import EvalConfig

    section = documented().split("## evaluate.py", 1)[1]
    keys = leaf_keys(OmegaConf.structured(EvalConfig))
    assert [k for k in keys if f"`{k}`" not in section] == []


def test_the_page_is_what_the_schemas_render(tmp_path):
    assert config_reference.main(["--check", str(PAGE)]) == 0
    edited = tmp_path / "edited.md"
    edited.write_text(
        documented().replace("`env.max_steps` | int | `100`", "`env.max_steps` | int | `50`")
    )
    assert config_reference.main(["--check", str(edited)]) == 1  # a hand edit is caught


def test_a_bound_and_a_doc_are_read_from_the_source():
    rows = {r[0]: r for r in config_reference.rows(agents.config_class("dqn"), "agent.")}
    key, type_, default, bound, doc = rows["agent.optimizer"]
    assert "RMSprop" in bound and "Adam" in bound and doc.startswith("Optimizer")
