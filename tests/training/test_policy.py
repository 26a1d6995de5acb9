"""pixelreach.load: a trained run as a policy in one line, for every agent kind, playing the
episodes evaluate.py plays; and Agent.load on a run's checkpoint."""

from __future__ import annotations

from pathlib import Path

import pytest

import pixelreach
from pixelreach.agent import AGENTS
from pixelreach.cli.checks import config_of
from pixelreach.training.evaluate import EvalConfig, evaluate
from pixelreach.training.loop import train

TINY = ["train.episodes=2", "env.max_steps=10", "train.video_episodes=0"]
RUNS = {  # a few seconds each, every agent of the registry
    "dqn": ["+experiment=debug"],
    "dqn_original": ["+experiment=debug", "agent=dqn_original"],
    "sac": ["+experiment=debug_sac"],
    "td3": ["+experiment=debug_sac", "agent=td3"],
}


def test_every_registered_agent_is_tried():
    assert set(RUNS) == set(AGENTS)


@pytest.fixture(scope="module", params=sorted(RUNS))
def run(request, tmp_path_factory):
    run_dir = tmp_path_factory.mktemp(request.param)
    train(config_of([*RUNS[request.param], *TINY]), run_dir)
    return request.param, run_dir


def test_a_loaded_run_plays_the_episodes_evaluate_plays(run):
    kind, run_dir = run
    policy = pixelreach.load(run_dir)
    assert policy.cfg.agent.kind == kind and policy.episodes == 2
    env = policy.make_env()
    try:
        mine = []
        for seed in range(2):  # evaluate.py resets episode k with seed + k
            obs, _ = env.reset(seed=seed)
            policy.reset()
            done, ret = False, 0.0
            while not done:
                obs, reward, terminated, truncated, info = env.step(policy.act(obs))
                ret, done = ret + reward, terminated or truncated
            mine.append((info["outcome"], info["distance"], info["step"], ret))
        played = [policy.play(env, seed=seed) for seed in range(2)]
    finally:
        env.close()
    theirs = evaluate(EvalConfig(checkpoint=str(run_dir), episodes=2))["per_episode"]
    expected = [(e["outcome"], e["final_distance"], e["length"], e["return"]) for e in theirs]
    assert mine == expected
    assert [(p.outcome, p.final_distance, p.length, p.ret) for p in played] == expected


def test_make_env_takes_any_env_key_otherwise(run):
    policy = pixelreach.load(run[1] / "checkpoint.pt")
    env = policy.make_env(max_steps=3)
    try:
        assert env.max_steps == 3 and env.cfg.control == policy.cfg.env.control
    finally:
        env.close()


def test_agent_load_reads_a_runs_checkpoint_or_names_what_it_needs(run):
    kind, run_dir = run
    policy = pixelreach.load(run_dir)
    env = policy.make_env()
    try:
        spaces = env.observation_space, env.action_space
        agent = AGENTS[kind].load(run_dir / "checkpoint.pt", *spaces)
        assert agent.cfg == policy.cfg.agent and agent.updates == policy.agent.updates
        other = next(
            k for k in sorted(AGENTS) if k != kind and not issubclass(AGENTS[k], AGENTS[kind])
        )
        with pytest.raises(ValueError, match=rf"holds an agent={kind} run.*pixelreach\.load"):
            AGENTS[other].load(run_dir / "checkpoint.pt", *spaces)
    finally:
        env.close()


def test_no_run_there_is_one_line_naming_the_path(tmp_path):
    with pytest.raises(ValueError, match=str(tmp_path)) as err:
        pixelreach.load(tmp_path)
    assert "\n" not in str(err.value)


def snippet(heading: str) -> str:
    """The first python block under ``heading`` of docs/api.md."""
    page = (Path(__file__).resolve().parents[2] / "docs" / "api.md").read_text()
    return page.split(heading, 1)[1].split("```python\n", 1)[1].split("```", 1)[0]


def test_the_pages_load_snippet_runs_as_written(run, capsys):
    code = snippet("## Load a trained run").replace("outputs/runs/<run>", str(run[1]))
    exec(compile(code, "docs/api.md", "exec"), {})
    assert capsys.readouterr().out.split()[1:] == [run[0], "2"]


def test_the_pages_headless_check_env_snippet_runs_as_written():
    exec(compile(snippet("## Check the env with Gymnasium"), "docs/api.md", "exec"), {})
