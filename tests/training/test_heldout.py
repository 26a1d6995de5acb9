"""Held-out evaluation during training, the curriculum it paces, and evaluate.py's placements."""

import json
from dataclasses import replace

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from pixelreach.env import PixelReachEnv
from pixelreach.training.episodes import play_greedy
from pixelreach.training.evaluate import EvalConfig, EvalError, evaluate
from pixelreach.training.finish import TIMINGS
from pixelreach.training.heldout import EvalRecord
from pixelreach.training.loop import train
from pixelreach.training.progress import Progress

from .test_train import small_cfg


def line_cfg(**train_kw):
    cfg = small_cfg(**train_kw)
    env = replace(cfg.env, target_randomize=True)
    return replace(cfg, env=env)


def strip(results: dict) -> dict:
    drop = {*TIMINGS, "config"}
    return {k: v for k, v in results.items() if k not in drop and not k.startswith("eval")}


def test_evaluating_changes_nothing_in_training(tmp_path):
    plain = train(line_cfg(), tmp_path / "plain")
    evaluated = train(line_cfg(eval_every=2, eval_episodes=3), tmp_path / "eval")
    assert strip(plain) == strip(evaluated)
    assert (tmp_path / "plain" / "episodes.csv").read_text() == (
        tmp_path / "eval" / "episodes.csv"
    ).read_text()
    history = evaluated["eval_history"]
    assert [h[0] for h in history] == [2, 4] and evaluated["eval_reach_rate"] == history[-1][1]
    walls = evaluated["eval_wall_seconds"]  # training time when each evaluation began
    assert len(walls) == 2 and 0 < walls[0] < walls[1] <= evaluated["wall_seconds"]
    events = EventAccumulator(str(tmp_path / "eval")).Reload()
    assert [e.step for e in events.Scalars("eval/reach_rate")] == [2, 4]


def test_the_curriculum_widens_the_range_as_evaluations_pass(tmp_path):
    cfg = line_cfg(eval_every=1, eval_episodes=2, curriculum=True, curriculum_threshold=0.0)
    results = train(replace(cfg, train=replace(cfg.train, episodes=4)), tmp_path)
    assert [h[2] for h in results["eval_history"]] == [0.25, 0.5, 0.75, 1.0]


def test_first_at_reads_the_eval_history():
    record = EvalRecord([10, 20, 30], [0.5, 0.92, 0.97], [1.0] * 3)
    assert record.first_at(0.9) == 20 and record.first_at(0.95) == 30 and record.first_at(1) is None


def test_evaluate_plays_the_runs_heldout_set_or_a_file(tmp_path):
    run = tmp_path / "run"
    cfg = line_cfg(eval_every=2, eval_episodes=3)
    train(cfg, run)
    trained = json.loads((run / "results.json").read_text())
    heldout = evaluate(EvalConfig(checkpoint=str(run), placements="heldout"))
    assert heldout["episodes"] == 3 and (run / "eval_clean_heldout.json").is_file()
    env = PixelReachEnv(target_randomize=True)
    try:
        placements = env.evaluation_placements(3, cfg.train.eval_seed)
    finally:
        env.close()
    assert sorted(p["target_x"] for p in placements) == pytest.approx([0.9, 1.1, 1.3])
    # the episodes training's last evaluation played: the same placements, seeds and result
    played = heldout["per_episode"]
    assert [e["placement"] for e in played] == placements
    assert [e["seed"] for e in played] == [cfg.train.eval_seed + i for i in range(3)]
    assert heldout["reach_rate"] == trained["eval_reach_rate"]
    chosen = tmp_path / "two.json"
    chosen.write_text(json.dumps([{"target_x": 1.0}, {"target_x": 1.2}]))
    assert evaluate(EvalConfig(checkpoint=str(run), placements=str(chosen)))["episodes"] == 2
    (tmp_path / "bad.json").write_text("[1, 2]")
    with pytest.raises(EvalError, match="list of reset-options dicts"):
        evaluate(EvalConfig(checkpoint=str(run), placements=str(tmp_path / "bad.json")))


class FirstAction:
    """A policy that always takes action 0 and counts the frames it was shown."""

    def __init__(self):
        self.calls = 0

    def begin_greedy_episode(self):
        pass

    def act(self, obs, greedy=False):
        self.calls += 1
        return 0


class Recorded(PixelReachEnv):
    def step(self, action):
        self.actions.append(action)
        return super().step(action)


def test_epsilon_nudges_the_greedy_policy_with_seeded_random_actions():
    env = Recorded(max_steps=40)
    try:
        runs = {}
        for epsilon in (0.0, 0.5, 0.5, 1.0):
            env.actions, agent = [], FirstAction()
            play_greedy(env, agent, seed=7, epsilon=epsilon)
            assert agent.calls == len(env.actions)  # it saw every frame, nudged or not
            runs.setdefault(epsilon, []).append(env.actions)
    finally:
        env.close()
    assert set(runs[0.0][0]) == {0}
    assert runs[0.5][0] == runs[0.5][1]  # the same seed, the same nudges
    assert 0 < runs[0.5][0].count(0) < len(runs[0.5][0])
    assert len(set(runs[1.0][0])) > 2  # all random: several of the arm's actions


def test_evaluate_with_epsilon_writes_its_own_file_and_refuses_a_probability_past_one(tmp_path):
    run = tmp_path / "run"
    train(line_cfg(), run)
    nudged = evaluate(EvalConfig(checkpoint=str(run), episodes=2, epsilon=0.05))
    assert nudged["epsilon"] == 0.05 and (run / "eval_clean_epsilon0.05.json").is_file()
    before = sorted(p.name for p in run.iterdir())
    with pytest.raises(EvalError, match=r"^epsilon=1.5 must be in \[0.0, 1.0\]$"):
        evaluate(EvalConfig(checkpoint=str(run), epsilon=1.5))
    assert sorted(p.name for p in run.iterdir()) == before


def test_evaluate_on_the_heldout_set_honours_episodes_or_refuses_more_than_it_has(tmp_path):
    run = tmp_path / "run"
    train(line_cfg(eval_every=2, eval_episodes=3), run)
    whole = evaluate(EvalConfig(checkpoint=str(run), placements="heldout"))
    assert whole["episodes"] == 3  # unset: every placement once
    first = evaluate(EvalConfig(checkpoint=str(run), placements="heldout", episodes=2))
    assert first["episodes"] == 2
    assert [e["placement"] for e in first["per_episode"]] == [
        e["placement"] for e in whole["per_episode"][:2]
    ]
    with pytest.raises(EvalError, match=r"^episodes=5 exceeds the 3 placements of placements="):
        evaluate(EvalConfig(checkpoint=str(run), placements="heldout", episodes=5))


def test_a_checkpoint_from_before_evaluations_kept_their_time_still_loads():
    saved = Progress(evals=EvalRecord([10, 20], [0.5, 0.9], [1.0, 1.0], [3.0, 6.0])).to_dict()
    del saved["evals"]["wall_seconds"]
    evals = Progress.from_dict(saved).evals
    assert evals.wall_seconds == [None, None]
    assert evals.summary()["eval_wall_seconds"] == [None, None]
