"""Each extension point takes a new member from one file: the five recipes of docs/extending.md,
run from the page itself, each registered from here and trained for two episodes through the
compose-validate-train path of train.py, with no edit to the package."""

from __future__ import annotations

import json
import re
import sys
import types
from pathlib import Path

import pytest
from hydra import compose, initialize_config_module

from pixelreach.agent import AGENTS
from pixelreach.env.registry import CONTROLS, REWARDS, ROBOTS, TASKS
from pixelreach.training.config import register, validate
from pixelreach.training.loop import train

PAGE = Path(__file__).resolve().parents[1] / "docs" / "extending.md"
RECIPES = {  # the page's section -> (the registry, the name its recipe registers)
    "An agent": (AGENTS, "random"),
    "A reward mode": (REWARDS, "constant"),
    "A task": (TASKS, "fixed_tube"),
    "A control mode": (CONTROLS, "half_step"),
    "A robot": (ROBOTS, "bent_arm"),
}


def recipe(section: str) -> str:
    """The python block of ``section`` on the page."""
    text = PAGE.read_text()
    body = text.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    return re.search(r"```python\n(.*?)```", body, re.S).group(1)


@pytest.fixture
def registered(request):
    """Run the section's recipe (it registers its class); unregister it afterwards."""
    registry, name = RECIPES[request.param]
    module = types.ModuleType(f"recipe_{name}")  # a module of its own, as a user's file is
    sys.modules[module.__name__] = module
    exec(compile(recipe(request.param), str(PAGE), "exec", dont_inherit=True), vars(module))
    try:
        yield registry[name]
    finally:
        registry.unregister(name)
        del sys.modules[module.__name__]


def trained(tmp_path: Path, *overrides: str) -> dict:
    """Two short episodes; with the DQN, its debug preset's small replay."""
    register()
    base = ["train.episodes=2", "env.max_steps=10", "train.video_episodes=1"]
    base += ["train.progress=false"] if "agent=random" in overrides else ["+experiment=debug"]
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        cfg = validate(compose("config", overrides=[*base, *overrides]))
    return train(cfg, tmp_path)


@pytest.mark.parametrize("registered", ["An agent"], indirect=True)
def test_a_random_agent_from_one_file(registered, tmp_path):
    results = trained(tmp_path, "agent=random")
    assert results["config"]["agent"]["kind"] == "random" and results["episodes"] == 2
    assert (tmp_path / "checkpoint.pt").is_file() and (tmp_path / "episodes.csv").is_file()


@pytest.mark.parametrize("registered", ["A reward mode"], indirect=True)
def test_a_constant_reward_from_one_file(registered, tmp_path):
    results = trained(tmp_path, "env.reward=constant")
    rows = (tmp_path / "episodes.csv").read_text().splitlines()
    header = rows[0].split(",")
    returns = [float(r.split(",")[header.index("return")]) for r in rows[1:]]
    lengths = [int(float(r.split(",")[header.index("length")])) for r in rows[1:]]
    assert returns == lengths  # 1 per step
    assert json.loads((tmp_path / "results.json").read_text())["episodes"] == 2 == len(returns)
    assert results["config"]["env"]["reward"] == "constant"


@pytest.mark.parametrize("registered", ["A task"], indirect=True)
def test_a_fixed_target_task_from_one_file(registered, tmp_path):
    from pixelreach.env import PixelReachEnv

    results = trained(tmp_path, "env.task=fixed_tube", "env.target_randomize=true")
    assert results["episodes"] == 2
    env = PixelReachEnv(task="fixed_tube", target_randomize=True)
    xs = {env.reset(seed=seed)[1]["target_x"] for seed in range(5)}
    env.close()
    assert len(xs) == 1 and xs.pop() == pytest.approx(1.1)  # randomized, it would draw five


@pytest.mark.parametrize("registered", ["A control mode"], indirect=True)
def test_a_half_step_control_from_one_file(registered, tmp_path):
    from pixelreach.env import PixelReachEnv

    results = trained(tmp_path, "env.control=half_step")
    assert results["episodes"] == 2
    moved = {}
    for control in ("position", "half_step"):
        env = PixelReachEnv(control=control)
        env.reset(seed=0)
        before = env.arm.angles.copy()
        env.step(0)  # joint 0 up by one increment
        moved[control] = float((env.arm.angles - before)[0])
        env.close()
    assert moved["half_step"] == pytest.approx(moved["position"] / 2)


@pytest.mark.parametrize("registered", ["A robot"], indirect=True)
def test_a_bent_arm_robot_from_one_file(registered, tmp_path):
    from pixelreach.env import PixelReachEnv

    results = trained(tmp_path, "env.robot=bent_arm")
    assert results["episodes"] == 2 and results["config"]["env"]["robot"] == "bent_arm"
    assert results["config"]["env"]["joint_delta"] == 0.1  # the robot's increment, recorded
    env = PixelReachEnv(robot="bent_arm")
    _, info = env.reset(seed=0)
    assert info["angles"].tolist() == [0.0, 0.75]
    env.step(0)  # joint1 up by one increment
    assert env.arm.angles.tolist() == pytest.approx([0.1, 0.75])
    env.close()


def test_every_registered_name_is_offered_where_a_user_looks():
    """The names validation accepts are the registries' own: a bad one lists them."""
    from pixelreach.env import PixelReachEnv

    keys = (("control", CONTROLS), ("task", TASKS), ("reward", REWARDS), ("robot", ROBOTS))
    for key, registry in keys:
        with pytest.raises(ValueError) as err:
            PixelReachEnv(**{key: "nope"})
        assert all(name in str(err.value) for name in registry), err.value
