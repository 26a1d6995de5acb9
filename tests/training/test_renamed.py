"""One name per idea: a key renamed for it is refused by its old name in one line naming the
new one, and a run saved under the old names loads in the new ones."""

from __future__ import annotations

import dataclasses

import pytest

from pixelreach.cli import checks
from pixelreach.training.config import Config

# old override -> what the refusal names
RENAMES = {
    "agent.replay_memory=5000": "was renamed agent.replay_size",
    "agent.eval_ema=0.998": "was renamed agent.policy_average, a Polyak weight per update",
    "+agent.eval_ema=0.998": "was renamed agent.policy_average",
    "agent=dqn_original agent.replay_memory=5000": "was renamed agent.replay_size",
}


@pytest.mark.parametrize("overrides", list(RENAMES))
def test_an_old_name_is_refused_naming_the_new_one(overrides: str) -> None:
    with pytest.raises(checks.Refused) as err:
        checks.config_of(overrides.split())
    line = str(err.value)
    assert "\n" not in line and RENAMES[overrides] in line
    assert overrides.split()[-1].lstrip("+").split("=")[0] in line


def test_a_run_saved_under_the_old_names_loads_in_the_new_ones() -> None:
    saved = dataclasses.asdict(Config())
    agent = dict(saved["agent"])
    agent["replay_memory"] = agent.pop("replay_size") // 2
    agent["eval_ema"] = 0.998
    del agent["policy_average"]
    cfg = Config.from_dict({**saved, "agent": agent})
    assert cfg.agent.replay_size == Config().agent.replay_size // 2
    assert cfg.agent.policy_average == pytest.approx(0.002)


def test_the_shared_ideas_have_one_name_in_every_agent() -> None:
    from pixelreach.training import agents

    for kind in agents.kinds():
        fields = {f.name for f in dataclasses.fields(agents.config_class(kind))}
        assert {"replay_size", "policy_average"} <= fields, kind
