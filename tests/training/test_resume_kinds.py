"""A resume of any registered agent's run reads that run's own schema (its saved agent.kind),
not the default agent's: the run's own value of any of its keys and ``agent=<its kind>`` are
accepted, another value or another agent refused in one line naming both, and ``train.*``
taken from the command line. In process through ``checks.prepare`` (the line train.py would
print), over one tiny run per agent; one subprocess checks the end to end once."""

from __future__ import annotations

import dataclasses
import json
import shutil
from dataclasses import asdict
from pathlib import Path

import pytest
import yaml

from pixelreach.cli import checks, resume
from pixelreach.training import agents
from pixelreach.training.config import Config, register
from pixelreach.training.loop import train

from .conftest import run_cli, tree
from .test_contract import tiny_cfg

KINDS = agents.kinds()


@pytest.fixture(autouse=True)
def _registered():
    register()


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[Path, Config]]:
    """A finished one-episode run of each agent, with its config."""
    register()
    root = tmp_path_factory.mktemp("kinds")
    out = {}
    for kind in KINDS:
        cfg = tiny_cfg(kind, episodes=1)
        train(cfg, root / kind)
        out[kind] = root / kind, cfg
    return out


def value(v) -> str:
    """``v`` as a Hydra override's value."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(value(x) for x in v) + "]"
    return f"'{v}'" if isinstance(v, str) else repr(v)


def flat(tree: dict, prefix: str = "") -> dict:
    """A nested dict's values by dotted key."""
    out = {}
    for k, v in tree.items():
        out |= flat(v, f"{prefix}{k}.") if isinstance(v, dict) else {f"{prefix}{k}": v}
    return out


def own_key(kind: str) -> str:
    """A number or flag of this agent's config that the default agent's lacks, where it has one:
    the keys the default's schema refused."""
    fields = {f.name: f.default for f in dataclasses.fields(agents.config_class(kind))}
    default = {f.name for f in dataclasses.fields(agents.config_class(agents.DEFAULT))}
    usable = [k for k, d in fields.items() if type(d) in (bool, int, float) and k != "lr"]
    return next((k for k in usable if k not in default), "gamma")


@pytest.mark.parametrize("kind", KINDS)
def test_a_resume_takes_every_key_of_its_run_at_its_own_value(runs, kind):
    run, cfg = runs[kind]
    own = [
        f"{k}={value(v)}" for k, v in flat(asdict(cfg)).items() if not k.startswith(resume.HONOURED)
    ]
    argv = checks.prepare([f"train.resume={run}", f"agent={kind}", *own, "train.episodes=2"])
    # Hydra gets what the resume takes, which composes and validates under any agent
    assert argv[:2] == [f"train.resume={run}", "train.episodes=2"]
    assert checks.validated(checks.composed(argv)).train.episodes == 2


@pytest.fixture
def checked(monkeypatch):
    """resume.check answering with the run's config: the refusals below come after it, and the
    test above reads each checkpoint back once already (a second or so each)."""

    def use(cfg: Config) -> None:
        monkeypatch.setattr(resume, "check", lambda *_, **__: cfg)

    return use


@pytest.mark.parametrize("flags", [[], ["--cfg", "job"]], ids=["run", "--cfg job"])
@pytest.mark.parametrize("kind", KINDS)
def test_a_resume_refuses_another_value_of_its_agents_key(runs, kind, checked, flags):
    """Under --cfg too: the printing flags check a resume's keys against its run's."""
    run, cfg = runs[kind]
    checked(cfg)
    key = own_key(kind)
    own = getattr(cfg.agent, key)
    other = not own if isinstance(own, bool) else own + 1 if isinstance(own, int) else own / 2
    before = tree(run)
    with pytest.raises(checks.Refused) as err:
        checks.prepare([*flags, f"train.resume={run}", f"agent.{key}={value(other)}"])
    assert str(err.value).startswith(
        f"bad config: agent.{key}={other!r} is not honoured by a resume: the run goes on with "
        f"its own agent.{key}={own!r}"
    )
    assert "\n" not in str(err.value)
    assert tree(run) == before


@pytest.mark.parametrize("kind", KINDS)
def test_cfg_job_of_a_resume_prints_the_runs_own_config(runs, kind, checked):
    """What the resume would train: the run's agent and keys, with the train.* named here."""
    run, cfg = runs[kind]
    checked(dataclasses.replace(cfg, train=dataclasses.replace(cfg.train, episodes=5)))
    key = own_key(kind)
    with pytest.raises(checks.Done) as done:
        checks.prepare(["--cfg", "job", f"train.resume={run}", "train.episodes=5"])
    printed = yaml.safe_load(str(done.value))
    assert printed["agent"]["kind"] == kind and printed["train"]["episodes"] == 5
    assert printed["agent"][key] == getattr(cfg.agent, key)


@pytest.mark.parametrize("kind", KINDS)
def test_a_resume_refuses_another_agent(runs, kind, checked):
    run, cfg = runs[kind]
    checked(cfg)
    other = next(k for k in KINDS if k != kind)
    with pytest.raises(checks.Refused) as err:
        checks.prepare([f"train.resume={run}", f"agent={other}", "train.episodes=2"])
    assert str(err.value).startswith(
        f"bad config: agent={other!r} is not honoured by a resume: the run goes on with its "
        f"own agent={kind!r}"
    )


def test_a_sac_run_resumes_with_its_own_keys(runs, tmp_path):
    src, cfg = runs["sac"]
    run = tmp_path / "run"
    shutil.copytree(src, run, ignore=shutil.ignore_patterns(resume.LOCK))
    key = own_key("sac")
    mine = [f"train.resume={run}", "agent=sac", f"agent.{key}={value(getattr(cfg.agent, key))}"]
    proc = run_cli("train.py", *mine, f"env.control={cfg.env.control}", "train.episodes=2")
    assert proc.returncode == 0, proc.stderr
    assert json.loads((run / "results.json").read_text())["episodes"] == 2
    assert "agent=sac" in (run / resume.LOG).read_text()  # the command line as typed
