"""The shortest-win search: its wins are real, none shorter exists, and bad configs are refused."""

import json

import numpy as np
import pytest

from pixelreach.cli.checks import config_of
from pixelreach.tools import shortest
from pixelreach.tools.bench import main


@pytest.fixture
def env(make_env):
    return make_env(obs="state", objective="gripper", target_x=1.0)


def replay(env, path, seed=0):
    env.reset(seed=seed)
    return [env.step(a)[-1]["outcome"] for a in path]


def test_the_path_found_wins_at_its_last_action_and_not_before(env):
    path, seen = shortest.shortest_win(env, seed=0, options={})
    assert path is not None and len(seen) > 1
    outcomes = replay(env, path)
    assert outcomes[-1] == "win" and all(o is None for o in outcomes[:-1])


def test_each_pose_is_visited_once_whatever_order_reached_it(env):
    _, seen = shortest.shortest_win(env, seed=0, options={})
    poses = {tuple(np.round(json.loads(key)[0]["targets"], 6)) for key in seen}
    assert len(poses) == len(seen)  # +a then +b and +b then +a land on one pose, one state


def test_no_shorter_win_exists(env):
    path, _ = shortest.shortest_win(env, seed=0, options={})
    env.set_max_steps(len(path) - 1)  # every win of fewer actions is still allowed
    assert shortest.shortest_win(env, seed=0, options={})[0] is None
    assert shortest.random_wins(env, seed=0, options={}, episodes=5) == 0.0


def test_the_search_covers_the_heldout_set_as_training_plays_it():
    cfg = config_of(["+experiment=task_1d", "train.eval_episodes=3"])
    report = shortest.search(cfg, random_episodes=2)
    rows, summary = report["placements"], report["summary"]
    assert [r["placement"] for r in rows] == [
        {"target_x": x} for x in (1.1, 0.9, 1.3)
    ]  # task_1d's held-out set of 3: the middle and both edges, in its shuffled order
    assert summary["placements"] == 3 and summary["winnable"] == 1.0
    low, high = summary["shortest_range"]
    assert low <= summary["shortest_median"] <= high
    assert all(r["shortest"] == len(r["actions"]) for r in rows)
    assert all(0.0 <= r["random_win_rate"] <= 1.0 for r in rows)


def test_the_command_prints_and_writes_its_figures(tmp_path, capsys):
    out = tmp_path / "shortest.json"
    assert main(["shortest", "--random", "1", "--out", str(out), "train.eval_episodes=2"]) == 0
    report = json.loads(out.read_text())
    assert report["summary"]["placements"] == 2 and report["machine"]["cpu_count"]
    assert "winnable 1.00" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["env.control=velocity"], "env.control=velocity must be position"),
        (["env.sim_gap=mild"], "env.sim_gap must be null"),
        (["env.dof=4"], "env.dof"),
        (["env.gama=1"], "env.gama"),
        (["--random", "-1"], "--random=-1 must be >= 0"),
    ],
)
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, args, named):
    out = tmp_path / "shortest.json"
    flags = [a for a in args if a.startswith("-") or a.lstrip("-").isdigit()]
    overrides = [a for a in args if a not in flags]
    with pytest.raises(SystemExit) as exit_:
        main(["shortest", *flags, "--out", str(out), *overrides])
    err = capsys.readouterr().err.strip().splitlines()
    assert exit_.value.code == 2 and len(err) == 1 and named in err[0], err
    assert not out.exists()


RUN = [
    "+experiment=debug",
    "env.target_randomize=true",
    "env.max_steps=15",
    "train.episodes=3",
    "train.eval_episodes=3",
    "train.video_episodes=0",
    "train.progress=false",
]


def test_trained_agents_are_counted_on_the_placements_they_played(tmp_path):
    from pixelreach.training.evaluate import EvalConfig, evaluate
    from pixelreach.training.loop import train

    cfg = config_of(RUN)
    train(cfg, tmp_path / "run")
    evaluated = evaluate(EvalConfig(checkpoint=str(tmp_path / "run"), placements="heldout"))
    runs = {str(tmp_path / "run"): shortest.heldout_episodes(str(tmp_path / "run"))}
    report = shortest.search(cfg, random_episodes=0, runs=runs)
    rows, summary = report["placements"], report["summary"]
    played = evaluated["per_episode"]
    assert [r["agent_wins"] for r in rows] == [int(e["outcome"] == "win") for e in played]
    assert summary["agent_win_rate"] == evaluated["reach_rate"]
    by_x = summary["agent_win_rate_by"]["target_x"]
    assert list(by_x) == ["0.9", "1.1", "1.3"]  # numeric order, each placement its own group

    other = config_of([*RUN[:-3], "train.eval_episodes=4"])
    with pytest.raises(ValueError, match="held-out placements are not this config's"):
        shortest.search(other, random_episodes=0, runs=runs)
    with pytest.raises(ValueError, match="placements=heldout"):
        shortest.heldout_episodes(str(tmp_path))
    (tmp_path / "eval_clean_heldout.json").write_text('{"reach_rate": 0.5}')  # an older file
    with pytest.raises(ValueError, match="no per-episode list"):
        shortest.heldout_episodes(str(tmp_path))


def test_agent_wins_are_summed_over_runs_and_grouped():
    rows = [
        {"placement": {"target_x": 0.9}, "shortest": 13},
        {"placement": {"target_x": 1.1}, "shortest": 11},
        {"placement": {"target_x": 1.3}, "shortest": 13},
    ]
    runs = {
        "a": [{"outcome": o} for o in ("win", "win", "ground")],
        "b": [{"outcome": o} for o in ("timeout", "win", "win")],
    }
    summary = shortest.agents_on(rows, runs)
    assert [r["agent_wins"] for r in rows] == [1, 2, 1]
    assert summary["agent_win_rate"] == pytest.approx(4 / 6)
    assert summary["agent_win_rate_by"]["shortest"] == {"11": 1.0, "13": 0.5}
    assert summary["agent_win_rate_by"]["target_x"] == {"0.9": 0.5, "1.1": 1.0, "1.3": 0.5}
