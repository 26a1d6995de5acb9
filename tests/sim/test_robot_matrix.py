"""Every robot x task x agent x observation trains two episodes through the compose-validate-
train path of train.py, or is refused in one line that names the robot and the reason."""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_module

from pixelreach.checks import ConfigError
from pixelreach.env.registry import ROBOTS
from pixelreach.training.config import register, validate
from pixelreach.training.loop import train

ROBOT_NAMES = ("udacity", "udacity4", "iiwa")  # the shipped ones (a recipe may add its own)
TASKS = {
    "tube": [],
    "tube_randomized": ["env.target_randomize=true"],
    "tube_moving": ["env.target_randomize=true", "env.target_speed=0.1"],
    "annulus": ["env.target_placement=annulus"],
    "point": ["env.task=point", "env.reward=shaped"],
}
AGENTS = {  # the agent's tiny preset; SAC and TD3 drive torques
    "dqn": ["+experiment=debug"],
    "dqn_original": ["+experiment=debug", "agent=dqn_original"],
    "sac": ["+experiment=debug_sac"],
    "td3": ["+experiment=debug_sac", "agent=td3"],
}
# The combinations that cannot work, and the bound each refusal names.
REFUSED = {("state", "dqn_original"): "env.obs='state'"}  # the original saw pixels only
# One case a robot in the default suite, the rest behind slow
FAST = {
    ("udacity", "tube", "dqn", "pixels"),
    ("udacity4", "annulus", "td3", "state"),
    ("iiwa", "point", "sac", "pixels"),
}


def overrides(robot: str, task: str, agent: str, obs: str) -> list[str]:
    dof = max(ROBOTS[robot].controlled)  # every joint the robot has
    common = [f"env.robot={robot}", f"env.dof={dof}", f"env.obs={obs}", "env.max_steps=10"]
    common += ["train.eval_episodes=2", "train.curriculum=true"]
    common += ["train.episodes=2", "train.video_episodes=0", "train.eval_every=2"]
    return [*AGENTS[agent], *TASKS[task], *common]


CASES = [
    pytest.param(
        robot,
        task,
        agent,
        obs,
        marks=() if (robot, task, agent, obs) in FAST else pytest.mark.slow,
        id=f"{robot}-{task}-{agent}-{obs}",
    )
    for robot in ROBOT_NAMES
    for task in TASKS
    for agent in AGENTS
    for obs in ("pixels", "state")
]


@pytest.mark.parametrize(("robot", "task", "agent", "obs"), CASES)
def test_trains_or_refuses_in_one_line(robot, task, agent, obs, tmp_path):
    register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        composed = compose("config", overrides=overrides(robot, task, agent, obs))
    refused = REFUSED.get((obs, agent))
    if refused is not None:
        with pytest.raises(ConfigError) as error:
            validate(composed)
        line = str(error.value)
        assert "\n" not in line and refused in line
        return
    results = train(validate(composed), tmp_path)
    assert results["episodes"] == 2
    assert results["config"]["env"]["robot"] == robot
    assert (tmp_path / "checkpoint.pt").is_file()
