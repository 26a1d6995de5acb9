"""Every numeric key, at its extremes: refused in one line, or it runs.

The keys are read from the schemas (every agent's, env's, train's and the top level's), so a key
added later is covered without a line here. Each draws 0, -1, huge, inf, nan and wrong types.
A value is either refused by the preflight in one line (a key named, no traceback, nothing
written) or accepted, and then two episodes train. The default suite checks a fixed sample
(Hypothesis, derandomized) in process; the slow one checks every case, and runs every
accepted one through the real command line.
"""

from __future__ import annotations

import dataclasses
import signal

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from docsgen.config_reference import rows
from pixelreach.agent import AGENTS
from pixelreach.cli import checks
from pixelreach.training import agents
from pixelreach.training.config import Config
from pixelreach.training.loop import train

from .test_contract import tiny_overrides

INT_VALUES = ("0", "-1", "1", str(2**31), str(2**63), "1e300", "nan", "abc", "[1]")
FLOAT_VALUES = ("0", "-1", "1e-300", "1e300", "-1e300", "inf", "-inf", "nan", "abc", "[1]")
OWN_OVERRIDES = ("train.episodes", "env.max_steps")  # the tiny run's own: drawn like the rest
SECONDS = 60  # an accepted case's two episodes, at most (a few seconds is typical)


def numeric_keys(kind: str) -> list[tuple[str, str]]:
    """(dotted key, type name) of every int or float leaf of agent=``kind``'s config. An agent
    whose config extends another agent's (dqn_original's, the DQN's) adds only its own keys:
    the rest are that agent's cases already."""
    schema = agents.config_class(kind)
    parents = [agents.config_class(k) for k in AGENTS if k != kind]
    parent = next((p for p in parents if issubclass(schema, p)), None)
    inherited = {f"agent.{f.name}" for f in dataclasses.fields(parent)} if parent else set()
    top = [] if parent else [r for r in rows(Config, "") if not r[0].startswith("agent")]
    out = []
    for key, type_name, *_ in top + rows(schema, "agent."):
        if key == "agent.kind" or "bool" in type_name or key in inherited:
            continue
        if "int" in type_name or "float" in type_name:
            out.append((key, type_name))
    return out


CASES = [
    (kind, key, value)
    for kind in AGENTS
    for key, type_name in numeric_keys(kind)
    for value in (FLOAT_VALUES if "float" in type_name else INT_VALUES)
]


def test_the_cases_cover_every_agent_and_the_env_and_train():
    keys = {key for _, key, _ in CASES}
    for key in ("agent.batch_size", "agent.lr", "agent.log_std_max", "agent.frame_stack"):
        assert key in keys
    assert any(k.startswith("env.camera.") for k in keys)
    assert any(k.startswith("train.") for k in keys) and "seed" in keys and "lr" in keys


def overrides(kind: str, key: str, value: str) -> list[str]:
    base = [o for o in tiny_overrides(kind, episodes=2) if o.partition("=")[0] != key]
    return [*base, f"{key}={value}"]


def outcome(kind: str, key: str, value: str) -> Config | str:
    """The validated config, or the refusal's one line."""
    try:
        return checks.config_of(overrides(kind, key, value))
    except checks.Refused as err:
        return str(err)


def check_refusal(line: str) -> None:
    assert "\n" not in line and line.startswith("bad "), line
    assert "=" in line, line  # names a key and its value


class TooLong(Exception):
    pass


def runs_two_episodes(cfg: Config, run_dir) -> None:
    """Train in process, within SECONDS (SIGALRM: the suite's workers run tests in their main
    thread)."""

    def alarm(signum, frame):
        raise TooLong(f"two episodes took over {SECONDS} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(SECONDS)
    try:
        result = train(cfg, run_dir)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    if result["stopped_by"] == "max_minutes":  # a limit shorter than an episode: one is played
        assert 1 <= result["episodes"] <= cfg.train.episodes
    else:
        assert result["episodes"] == cfg.train.episodes


@settings(
    max_examples=25,
    derandomize=True,  # the same sample on every run and machine
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(case=st.sampled_from(CASES))
def test_an_extreme_value_is_refused_in_one_line_or_runs(case, tmp_path_factory):
    kind, key, value = case
    got = outcome(kind, key, value)
    if isinstance(got, str):
        check_refusal(got)
    else:
        runs_two_episodes(got, tmp_path_factory.mktemp("run"))


@pytest.mark.slow
@pytest.mark.parametrize("kind", sorted({kind for kind, _, _ in CASES}))
def test_every_extreme_value_of_every_key_is_refused_in_one_line_or_runs(kind, tmp_path):
    """All cases in process, then each accepted one through train.py, within SECONDS."""
    from tests.training.conftest import one_line_error, run_cli

    accepted = []
    for k, key, value in CASES:
        if k != kind:
            continue
        got = outcome(kind, key, value)
        if isinstance(got, str):
            check_refusal(got)
        else:
            accepted.append((key, value))
    assert accepted  # 1, and the like, are values every key takes
    for i, (key, value) in enumerate(accepted):
        run = tmp_path / f"run{i}"
        proc = run_cli(
            "train.py", *overrides(kind, key, value), f"hydra.run.dir={run}", timeout=SECONDS
        )
        if proc.returncode != 0:  # refused at run time: still one line, nothing half-written
            line = one_line_error(proc)
            assert "Traceback" not in proc.stderr, (key, value, proc.stderr[-2000:])
            raise AssertionError(f"{key}={value} passed the preflight, then failed: {line}")
