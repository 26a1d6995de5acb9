"""evaluate.py's arguments and a placement's keys, at their extremes: refused in one line, or
they run, as test_bounds holds train's keys.

The arguments are read from evaluate's schema (EvalConfig) and the placement keys from each
task's own (Task.placement_schema, plus another placement's keys), so a key added later is
covered without a line here. An argument is refused by evaluate's preflight (nothing written)
or evaluates one episode of a tiny run; a placement is refused by the task in one line naming
its key, or the env resets with it and steps. The default suite checks a fixed sample; the
slow one checks every case.
"""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_module
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf

from docsgen.config_reference import rows
from pixelreach.checks import ConfigError
from pixelreach.cli import checks
from pixelreach.cli.app import check_evaluate
from pixelreach.env import PixelReachEnv
from pixelreach.training import evaluate as ev
from pixelreach.training.loop import train

from .conftest import tree
from .test_bounds import FLOAT_VALUES, INT_VALUES, check_refusal
from .test_contract import tiny_cfg

TEXT_VALUES = ("abc", "[mild]", "1", "-1", "nan", "''", "null", "{a: 1}")


def argument_cases() -> list[tuple[str, str]]:
    out = []
    for key, type_name, *_ in rows(ev.EvalConfig, ""):
        if key in ("checkpoint", "video"):  # the run under test; a bool Hydra types itself
            continue
        number = "int" in type_name or "float" in type_name
        values = FLOAT_VALUES if "float" in type_name else INT_VALUES if number else TEXT_VALUES
        out += [(key, v) for v in values]
    return out


ARGUMENT_CASES = argument_cases()

# Each task and placement kind, as a config of the env (EnvConfig keys).
TASKS = {
    "fixed": {},
    "line": {"target_randomize": True},
    "moving": {"target_speed": 0.3},
    "annulus": {"target_placement": "annulus", "dof": 3, "base_limit": 1.6},
    "point": {"task": "point", "reward": "sparse", "control": "torque"},
}
PLACEMENT_VALUES = (0, -1, 1.0, 1e-300, 1e300, -1e300, "inf", "nan", "abc", [1], None, True)


def env_of(kind: str) -> PixelReachEnv:
    return PixelReachEnv(obs="state", max_steps=3, **TASKS[kind])


def placement_cases() -> list[tuple[str, str, object]]:
    keys = set()
    for kind in TASKS:
        env = env_of(kind)
        keys |= set(env.task.placement_schema({})) | {"angles"}
        env.close()
    # every kind meets every key: its own and the other placements'
    return [(kind, key, v) for kind in TASKS for key in sorted(keys) for v in PLACEMENT_VALUES]


PLACEMENT_CASES = placement_cases()


def test_the_cases_cover_every_argument_and_every_tasks_keys():
    assert {k for k, _ in ARGUMENT_CASES} >= {"episodes", "seed", "epsilon", "sim_gap", "render"}
    keys = {k for _, k, _ in PLACEMENT_CASES}
    assert keys >= {"target_x", "target_radius", "goal_angle", "target_direction", "angles"}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    path = tmp_path_factory.mktemp("bounds") / "run"
    ev.register()  # evaluate's schema, as its entry point does
    train(tiny_cfg("dqn-state", episodes=1), path)
    return path


def argument_outcome(run_dir, key: str, value: str) -> dict | str:
    """The results of one episode, or the refusal's one line (nothing written either way but
    the results)."""
    argv = [f"checkpoint={run_dir}", *([] if key == "episodes" else ["episodes=1"])]
    argv.append(f"{key}={value}")
    before = tree(run_dir)
    try:
        check_evaluate(argv)
    except checks.Refused as err:
        assert tree(run_dir) == before
        return str(err)
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        args = OmegaConf.to_object(compose("evaluate", overrides=argv))
    try:
        return ev.evaluate(args)
    except ev.EvalError as err:  # found once the run is read (epsilon on a continuous agent)
        assert tree(run_dir) == before
        return f"bad {err}"


def placement_outcome(envs: dict, kind: str, key: str, value) -> str | None:
    """The refusal's one line, or None once the env has reset with the placement and stepped."""
    value = float(value) if value in ("inf", "nan") else value
    if key == "angles" and isinstance(value, (int, float)):
        value = [value] * envs[kind].n_joints  # each joint at it
    env = envs[kind]
    try:
        env.task.check_placement({key: value}, "[0].")
    except ConfigError as err:
        line = f"bad placements: {err}"
        assert f"[0].{key}=" in line
        with pytest.raises(ConfigError):  # reset refuses it the same way
            env.reset(seed=0, options={key: value})
        return line
    env.reset(seed=0, options={key: value})
    env.step(env.action_space.sample())
    return None


@pytest.fixture(scope="module")
def envs():
    made = {kind: env_of(kind) for kind in TASKS}
    yield made
    for env in made.values():
        env.close()


SAMPLE = settings(
    max_examples=12,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


@SAMPLE
@given(case=st.sampled_from(ARGUMENT_CASES))
def test_an_extreme_argument_is_refused_in_one_line_or_evaluates(case, run_dir):
    got = argument_outcome(run_dir, *case)
    if isinstance(got, str):
        check_refusal(got)
    else:
        assert got["episodes"] >= 1 and 0.0 <= got["reach_rate"] <= 1.0


@settings(SAMPLE, max_examples=30)
@given(case=st.sampled_from(PLACEMENT_CASES))
def test_an_extreme_placement_is_refused_in_one_line_or_plays(case, envs):
    got = placement_outcome(envs, *case)
    if got is not None:
        check_refusal(got)


@pytest.mark.slow
def test_every_extreme_argument_and_placement_is_refused_in_one_line_or_runs(run_dir, envs):
    accepted = []
    for key, value in ARGUMENT_CASES:
        got = argument_outcome(run_dir, key, value)
        if isinstance(got, str):
            check_refusal(got)
        else:
            accepted.append(key)
    assert {"episodes", "seed", "epsilon"} <= set(accepted)  # 1 and 0 are values each takes
    played = []
    for case in PLACEMENT_CASES:
        got = placement_outcome(envs, *case)
        if got is None:
            played.append(case[1])
        else:
            check_refusal(got)
    assert {"target_x", "goal_angle", "angles"} <= set(played)
